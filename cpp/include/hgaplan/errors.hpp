#pragma once
/// @file
/// The exceptions hgaplan throws. Each message names the offending place ("obstacles[2] (\"B\")",
/// "robot.links[3]", "planner.population") and the problem.
#include <cstddef>
#include <stdexcept>
#include <string>

namespace hgaplan {

/// How printable() writes a byte it does not keep.
enum class Escape {
    /// Control characters (below 0x20, and 0x7f) as \u00XX, every other byte kept: text from a
    /// parsed (so valid UTF-8) document, where a NUL would cut the message short in Python and a
    /// newline split it.
    control,
    /// Every byte outside printable ASCII as \xNN: raw input that may not be UTF-8 (a message
    /// that is not valid UTF-8 reaches Python as an empty ScenarioError).
    hex,
    /// Every byte outside printable ASCII as '?': a command-line argument quoted in a one-line error.
    question_mark,
};

/// The first `max_bytes` bytes of `text`, fit to quote in a message (see Escape).
inline std::string printable(const std::string& text, Escape escape, std::size_t max_bytes = std::string::npos) {
    static const char* digits = "0123456789abcdef";
    std::string out;
    out.reserve(text.size() < max_bytes ? text.size() : max_bytes);
    for (std::size_t i = 0; i < text.size() && i < max_bytes; ++i) {
        const auto b = static_cast<unsigned char>(text[i]);
        const bool keep = escape == Escape::control ? b >= 0x20 && b != 0x7f : b >= 0x20 && b < 0x7f;
        if (keep) {
            out += text[i];
        } else if (escape == Escape::question_mark) {
            out += '?';
        } else {
            out += escape == Escape::control ? "\\u00" : "\\x";
            out += digits[b >> 4];
            out += digits[b & 15];
        }
    }
    return out;
}

/// Bad input: a scenario, option or argument that cannot be used. Python sees it as
/// hgaplan.ScenarioError (a ValueError); hga_plan prints it on one line and exits 2.
class ScenarioError : public std::invalid_argument {
public:
    explicit ScenarioError(const std::string& message) : std::invalid_argument(message) {}
};

/// A plan was stopped on request (Ctrl-C from Python, a cancel flag).
class Cancelled : public std::runtime_error {
public:
    Cancelled() : std::runtime_error("planning was cancelled") {}
};

}  // namespace hgaplan
