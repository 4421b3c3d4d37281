#!/usr/bin/env python3
"""Writes one machine-readable record of a benchmark run under bench/records/ (JSON: the benchmark,
the command, the date, the git revision of the tree, the machine, the figures). Standard library
only, so that any python3 runs it.

usage: bench/record.py NAME --command "CMD" [--note TEXT] KEY=VALUE ...
       (a VALUE that parses as a number is stored as one)
"""
import argparse
import datetime
import json
import os
import platform
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def git(*args):
    try:
        return subprocess.run(["git", *args], cwd=HERE, capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return ""


def machine():
    cpu = ""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {"cpu": cpu or platform.processor(), "logical_cpus": os.cpu_count(),
            "system": f"{platform.system()} {platform.release()}", "hostname": platform.node()}


def value(text):
    try:
        return int(text)
    except ValueError:
        try:
            return float(text)
        except ValueError:
            return text


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("name")
    p.add_argument("--command", required=True)
    p.add_argument("--note", default="")
    p.add_argument("figures", nargs="*", help="KEY=VALUE")
    a = p.parse_intermixed_args(argv)  # (figures may follow the options)
    figures = {}
    for kv in a.figures:
        if "=" not in kv:
            p.error(f"{kv}: a figure is KEY=VALUE")
        k, v = kv.split("=", 1)
        figures[k] = value(v)
    now = datetime.datetime.now(datetime.timezone.utc)
    revision = git("rev-parse", "HEAD") or "unknown"
    record = {"benchmark": a.name, "date": now.strftime("%Y-%m-%dT%H:%M:%SZ"),
              "git_revision": revision,
              "git_dirty": bool(git("status", "--porcelain", "--untracked-files=no")),
              "command": a.command, "machine": machine(), "note": a.note, "figures": figures}
    os.makedirs(os.path.join(HERE, "records"), exist_ok=True)
    path = os.path.join(HERE, "records",
                        f"{now.strftime('%Y%m%dT%H%M%SZ')}-{a.name}-{revision[:12]}.json")
    with open(path + ".tmp", "w") as f:
        json.dump(record, f, indent=2)
        f.write("\n")
    os.replace(path + ".tmp", path)
    print(f"record: {os.path.relpath(path)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
