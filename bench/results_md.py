"""Shared by the bench scripts: the CPU model, and writing a marked section of a Markdown file
(bench/RESULTS.md)."""
import os


def replace_section(path, begin, end, text):
    """Replaces the lines from `begin` to `end` (markers included, and `text` must hold them) in the
    file at `path`, or appends `text` if the markers are not there yet."""
    old = open(path).read() if os.path.exists(path) else "# Benchmark results\n"
    if begin in old and end in old:
        new = old[:old.index(begin)] + text + old[old.index(end) + len(end):]
    else:
        new = old.rstrip("\n") + "\n\n" + text + "\n"
    with open(path, "w") as f:
        f.write(new)


def cpu_model():
    """The CPU's model name from /proc/cpuinfo, "unknown" if it gives none."""
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    return "unknown"
