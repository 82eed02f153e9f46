"""What the 3D measurement scripts share: the identity a reference file states (commit, date,
machine, command) and writing OUT.json / OUT.md under temporary names, renamed when complete."""
import datetime
import shlex
import json
import os
import subprocess
import sys


def identity(script, machine, **fields):
    """The commit (with -dirty for uncommitted changes to tracked files), date, machine and command."""
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], capture_output=True,
                           text=True).stdout.strip()
    meta = {"commit": commit + ("-dirty" if dirty else ""), "date": datetime.date.today().isoformat(),
            "machine": machine, "command": f"bench/scripts/{script} " + shlex.join(sys.argv[1:])}
    meta.update(fields)
    return meta


def write_atomically(path, text):
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def write_json_and_markdown(out, meta, rows, markdown_text):
    os.makedirs(os.path.dirname(out) or ".", exist_ok=True)
    write_atomically(out + ".json", json.dumps({"meta": meta, "runs": rows}, indent=1))
    write_atomically(out + ".md", markdown_text)
