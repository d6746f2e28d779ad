#!/usr/bin/env python3
"""Regenerates the outputs in docs/errors.md by running each example.

Usage: scripts/update-errors-doc.py [PATH-TO-scriber]   (default: target/debug/scriber)

Each ```toml file=NAME (or xml, svg) block sets a file for the examples that follow it in its section
(## heading); each ```console block runs its `$ scriber ...` line in a fresh folder holding
those files, and its output and exit status are written back under it. The test
crates/scriber-cli/tests/it/errors_doc.rs checks the same, so run this after changing a message.
"""
import os
import re
import subprocess
import sys
import tempfile

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
binary = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "target/debug/scriber"))
doc_path = os.path.join(root, "docs/errors.md")
lines = open(doc_path, encoding="utf-8").read().split("\n")

out, files, i = [], {}, 0
while i < len(lines):
    line = lines[i]
    if line.startswith("## "):
        files = {}
    match = re.fullmatch(r"```\w+ file=(\S+)", line)
    if match:
        end = lines.index("```", i + 1)
        files[match.group(1)] = "\n".join(lines[i + 1 : end]) + "\n"
        out.extend(lines[i : end + 1])
        i = end + 1
        continue
    if line == "```console":
        end = lines.index("```", i + 1)
        command = lines[i + 1]
        assert command.startswith("$ scriber "), command
        with tempfile.TemporaryDirectory() as folder:
            for name, text in files.items():
                with open(os.path.join(folder, name), "w", encoding="utf-8") as f:
                    f.write(text)
            run = subprocess.run([binary] + command.split()[2:], cwd=folder, capture_output=True, text=True)
        printed = (run.stdout + run.stderr).rstrip("\n")
        out.extend(["```console", command] + printed.split("\n") + ["$ echo $?", str(run.returncode), "```"])
        i = end + 1
        continue
    out.append(line)
    i += 1

open(doc_path, "w", encoding="utf-8").write("\n".join(out))
