// The GA's operators one by one: streams, ranking and selection, crossover, mutation, the pool.
#include "hgaplan/genetic/genetic.hpp"
#include "hgaplan/genetic/random.hpp"
#include "hgaplan/genetic/thread_pool.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <set>
#include <stdexcept>
#include <vector>

using namespace hgaplan;

TEST_CASE("random streams are reproducible and positions give different streams") {
    Rng a(derive_seed(7, 1, 2, 3)), b(derive_seed(7, 1, 2, 3));
    for (int i = 0; i < 100; ++i) CHECK(a.next() == b.next());
    std::set<std::uint64_t> seeds;
    for (std::uint64_t g = 0; g < 20; ++g)
        for (std::uint64_t s = 0; s < 20; ++s) seeds.insert(derive_seed(7, 0, g, s));
    CHECK(seeds.size() == 400);
    CHECK(derive_seed(7, 0, 1, 2) != derive_seed(7, 0, 2, 1));
    CHECK(derive_seed(7, 0) != derive_seed(8, 0));
    Rng r(1);
    double sum = 0.0, sq = 0.0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
        const double u = r.uniform();
        CHECK_UNARY(u >= 0.0);
        CHECK_UNARY(u < 1.0);
        const double z = r.normal();
        sum += z;
        sq += z * z;
        const auto k = r.below(7);
        CHECK_UNARY(k < 7);
    }
    CHECK(std::fabs(sum / n) < 0.01);
    CHECK(std::fabs(sq / n - 1.0) < 0.02);
}

TEST_CASE("ranking puts every valid chromosome first, then lower fitness, then lower index") {
    std::vector<Evaluation> e(5);
    e[0] = {0.5, 0.5, 0.0, true};
    e[1] = {0.001, 0.000001, 0.0, false};  // tiny F but invalid: the literal formula would rank it first
    e[2] = {0.2, 0.2, 0.0, true};
    e[3] = {0.2, 0.2, 0.0, true};  // tie with 2: index breaks it
    e[4] = {3.0, 0.003, 0.0, false};
    const std::vector<std::size_t> order = rank_order(e);
    CHECK(order == std::vector<std::size_t>{2, 3, 0, 1, 4});
}

TEST_CASE("selection keeps exactly the better half") {
    for (std::size_t n : {2u, 3u, 10u, 11u, 100u}) {
        Rng rng(n);
        std::vector<Evaluation> e(n);
        for (auto& x : e) {
            x.valid = rng.bernoulli(0.5);
            x.distance = rng.uniform();
            x.fitness = (x.valid ? 1.0 : 1000.0) * x.distance;
        }
        const std::vector<std::size_t> kept = select_better_half(e);
        CHECK(kept.size() == std::max<std::size_t>(1, n / 2));
        CHECK(kept.size() == survivor_count(n));
        std::vector<bool> is_kept(n, false);
        for (std::size_t i : kept) is_kept[i] = true;
        CHECK(std::set<std::size_t>(kept.begin(), kept.end()).size() == kept.size());
        for (std::size_t i = 0; i < n; ++i) {
            if (!is_kept[i]) continue;
            for (std::size_t j = 0; j < n; ++j) {
                if (!is_kept[j]) CHECK(ranks_before(e[i], i, e[j], j));
            }
        }
        // Best first.
        for (std::size_t r = 1; r < kept.size(); ++r) CHECK(ranks_before(e[kept[r - 1]], kept[r - 1], e[kept[r]], kept[r]));
    }
}

TEST_CASE("crossover only exchanges same-position genes") {
    const std::size_t k = 8;
    Rng rng(3);
    int exchanged = 0, kept_pairs = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        std::vector<double> a(k), b(k);
        for (std::size_t i = 0; i < k; ++i) {
            a[i] = 100.0 + static_cast<double>(i) + 0.25 * trial;
            b[i] = -100.0 - static_cast<double>(i) - 0.25 * trial;
        }
        const std::vector<double> pa = a, pb = b;
        crossover_genes(a.data(), b.data(), k, 0.9, rng);
        bool changed = false;
        for (std::size_t i = 0; i < k; ++i) {
            // Gene i comes from position i of one parent and its partner holds the other one.
            const bool straight = a[i] == pa[i] && b[i] == pb[i];
            const bool swapped = a[i] == pb[i] && b[i] == pa[i];
            CHECK_UNARY(straight || swapped);
            changed = changed || swapped;
        }
        (changed ? exchanged : kept_pairs) += 1;
    }
    // rate 0.9 with each position swapped with probability 1/2: about 90% of pairs change.
    CHECK(exchanged > 1700);
    CHECK(kept_pairs > 100);
    std::vector<double> a(k, 1.0), b(k, 2.0);
    Rng never(5);
    for (int t = 0; t < 100; ++t) crossover_genes(a.data(), b.data(), k, 0.0, never);
    CHECK(std::all_of(a.begin(), a.end(), [](double v) { return v == 1.0; }));
}

TEST_CASE("mutation frequencies rise from the base joint to the tip and genes stay in limits") {
    const std::size_t k = 6;
    const std::vector<double> rates = mutation_rates(k, 0.05, 0.3);
    REQUIRE(rates.size() == k);
    CHECK(rates.front() == doctest::Approx(0.05));
    CHECK(rates.back() == doctest::Approx(0.3));
    std::vector<JointLimit> limits(k, JointLimit{-1.0, 1.0});
    limits[2] = {0.2, 0.25};  // a narrow joint
    Rng rng(11);
    std::vector<int> changes(k, 0);
    const int trials = 100000;
    for (int t = 0; t < trials; ++t) {
        std::vector<double> g(k);
        random_genes(g.data(), limits, rng);
        for (std::size_t i = 0; i < k; ++i) {
            CHECK_UNARY(g[i] >= limits[i].lo);
            CHECK_UNARY(g[i] <= limits[i].hi);
        }
        const std::vector<double> before = g;
        mutate_genes(g.data(), limits, rates, 0.5, rng);
        for (std::size_t i = 0; i < k; ++i) {
            if (g[i] != before[i]) ++changes[i];
            CHECK_UNARY(g[i] >= limits[i].lo);
            CHECK_UNARY(g[i] <= limits[i].hi);
        }
    }
    for (std::size_t i = 0; i < k; ++i) {
        const double measured = static_cast<double>(changes[i]) / trials;
        // Binomial standard deviation is below 0.0015 here: 0.006 is four of them.
        CHECK(std::fabs(measured - rates[i]) < 0.006);
        if (i > 0) CHECK(changes[i] > changes[i - 1]);
    }
}

TEST_CASE("thread pool covers every index once and carries the first exception back") {
    for (unsigned threads : {1u, 2u, 4u}) {
        ThreadPool pool(threads);
        CHECK(pool.size() == threads);
        for (std::size_t n : {0u, 1u, 7u, 1000u}) {
            std::vector<std::atomic<int>> hits(n);
            for (auto& h : hits) h = 0;
            std::atomic<bool> too_big{false};
            pool.parallel_for(n, 3, [&](std::size_t b, std::size_t e) {
                if (e - b > 3) too_big = true;
                for (std::size_t i = b; i < e; ++i) ++hits[i];
            });
            CHECK_FALSE(too_big.load());
            for (auto& h : hits) CHECK(h.load() == 1);
        }
        CHECK_THROWS_WITH_AS(pool.parallel_for(100, 1,
                                               [](std::size_t b, std::size_t) {
                                                   if (b == 37 || b == 80) throw std::runtime_error("boom");
                                               }),
                             "boom", std::runtime_error);
        // The pool is usable after an exception.
        std::atomic<int> total{0};
        pool.parallel_for(50, 5, [&](std::size_t b, std::size_t e) { total += static_cast<int>(e - b); });
        CHECK(total.load() == 50);
    }
}

TEST_CASE("thread pool: many small loops in quick succession, no body runs outside its own loop") {
    // The caller does not wait for workers that claimed nothing (they may wake after the loop
    // returned): each loop's body must run only while that loop is current, each index once.
    for (unsigned threads : {2u, 4u}) {
        ThreadPool pool(threads);
        std::atomic<std::size_t> current{0};
        std::atomic<int> outside{0}, wrong{0};
        for (std::size_t loop = 1; loop <= 5000; ++loop) {
            current = loop;
            const std::size_t n = 1 + loop % 5;
            std::vector<std::atomic<int>> hits(n);
            for (auto& h : hits) h = 0;
            pool.parallel_for(n, 1, [&, loop](std::size_t b, std::size_t e) {
                if (current.load() != loop) ++outside;
                for (std::size_t i = b; i < e; ++i) ++hits[i];
            });
            current = 0;
            for (auto& h : hits) wrong += h.load() == 1 ? 0 : 1;
        }
        CHECK(outside.load() == 0);
        CHECK(wrong.load() == 0);
    }
}
