"""The machine a report was measured on, the commit it was built from, and a process's peak memory."""

from __future__ import annotations

import math
import os
import platform
import subprocess
from pathlib import Path
from typing import Optional

_HERE = Path(__file__).resolve().parent


def cpu_model(default: str) -> str:
    """The CPU's model name from /proc/cpuinfo, for the reports' machine line; `default` elsewhere."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return default


def os_name() -> str:
    """PRETTY_NAME of /etc/os-release ("Debian GNU/Linux 12 (bookworm)"), else platform.platform()."""
    name = platform.platform()
    try:
        for line in Path("/etc/os-release").read_text().splitlines():
            if line.startswith("PRETTY_NAME="):
                name = line.split("=", 1)[1].strip().strip('"')
    except OSError:
        pass
    return name


def load_average() -> list[float]:
    """The 1, 5 and 15 minute load averages (NaN where the OS has none)."""
    return list(os.getloadavg()) if hasattr(os, "getloadavg") else [math.nan] * 3


def git_commit(directory: Path = _HERE) -> Optional[str]:
    """The short commit of the git checkout holding ``directory``; None outside one (or without git)."""
    try:
        run = subprocess.run(["git", "-C", str(directory), "rev-parse", "--short", "HEAD"], capture_output=True,
                             text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return None
    return run.stdout.strip() if run.returncode == 0 else None


def _has_uncommitted_changes(directory: Path) -> bool:
    try:
        run = subprocess.run(["git", "-C", str(directory), "status", "--porcelain", "--untracked-files=no"],
                             capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.SubprocessError):
        return False
    return bool(run.stdout.strip())


def machine_info() -> dict:
    """The benchmark report's machine: nproc, cpu, os, python, load_average (at the call) and the
    commit of the package's checkout ("" outside one)."""
    return {"nproc": os.cpu_count(), "cpu": cpu_model("unknown"), "os": os_name(), "python": platform.python_version(),
            "load_average": load_average(), "commit": git_commit() or ""}


def machine_line() -> str:
    """The reproduction report's machine: ``CPU, N logical cores, Linux 6.1..., Python 3.11.2``."""
    cpu = cpu_model(platform.processor() or platform.machine())
    return f"{cpu}, {os.cpu_count()} logical cores, {platform.system()} {platform.release()}, Python {platform.python_version()}"


def revision() -> str:
    """``hgaplan 0.x, commit abc1234`` (with a note when the checkout has uncommitted changes):
    the checkout of the working directory, else the package's; the version alone outside one."""
    from .. import __version__

    for where in (Path.cwd(), _HERE):
        commit = git_commit(where)
        if commit is not None:
            dirty = " (with uncommitted changes)" if _has_uncommitted_changes(where) else ""
            return f"hgaplan {__version__}, commit {commit}{dirty}"
    return f"hgaplan {__version__}"


def peak_rss_mb() -> float:
    """This process's peak resident memory in MiB: VmHWM of /proc/self/status, its own high-water
    mark (ru_maxrss would include the parent's at fork time: Linux keeps it across exec, e.g. a
    pytest process that held a 65 MiB document), else ru_maxrss."""
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) / 1024
    except OSError:
        pass
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
