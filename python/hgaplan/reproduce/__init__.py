"""``python -m hgaplan reproduce``: the experiments of the paper's section 4, measured and reported.

For every example scene it plans with the hierarchical GA (``mode="hga"``: each IG's population
seeded from the previous one) and with the conventional GA (a random population for every IG),
over many seeds, with the paper's configuration-only collision check and with our certified motion
check; then it sweeps the population size (convergence, the paper's Figure 14), the inherited
fraction and the smoothness weight. It writes PNG figures, an animated GIF, ``results.json`` (every
run's summary) and ``report.md``, where each measured figure stands next to the paper's claim with a
verdict.

Runs are independent jobs handed to :class:`hgaplan.experiments.Runner` (a process pool; each plan
runs in process through :func:`hgaplan.experiments.run_plan`, single-threaded, which gives the same
result as any thread count).

Modules: :mod:`.settings` (what a full and a quick run do), :mod:`.jobs` (one plan, the job lists),
:mod:`.figures`, :mod:`.report` (``report.md``), :mod:`.cli` (the command).
"""


from .cli import main
from .figures import make_figures
from .jobs import comparison_jobs, run_all, run_one, sweep_jobs
from .report import Report, reached_generations, reduction, variation_verdict, write_report
from .settings import CHECKS, DESCRIPTIONS, FULL, MODES, OWN_EXAMPLES, PAPER_EXAMPLES, PAPER_SEEDING, QUICK, Settings

__all__ = [
    "CHECKS",
    "DESCRIPTIONS",
    "FULL",
    "MODES",
    "OWN_EXAMPLES",
    "PAPER_EXAMPLES",
    "PAPER_SEEDING",
    "QUICK",
    "Report",
    "Settings",
    "comparison_jobs",
    "main",
    "make_figures",
    "reached_generations",
    "reduction",
    "run_all",
    "run_one",
    "sweep_jobs",
    "variation_verdict",
    "write_report",
]
