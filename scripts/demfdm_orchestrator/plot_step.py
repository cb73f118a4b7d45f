"""The plotting step after a run, sweep or ensemble: one of our plot scripts (scripts/NAME DIR) run with Debian's
python3. Its failure is reported and changes nothing of the results; a repository without the script has no
plotting step."""
import os
import shlex
import subprocess
import sys


def run_plot_script(repo_root, name, out_dir, console, whose="the run's"):
    script = os.path.join(repo_root, "scripts", name)
    if not os.path.isfile(script):
        return
    python = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
    command = [script, out_dir] if os.access(script, os.X_OK) else [python, script, out_dir]
    console.note(f"plotting: {' '.join(shlex.quote(c) for c in command)}")
    try:
        done = subprocess.run(command, stdin=subprocess.DEVNULL)
    except OSError as e:
        console.note(f"plotting failed: cannot run {script}: {e.strerror} ({whose} results are unaffected)")
        return
    if done.returncode != 0:
        console.note(f"plotting failed with exit code {done.returncode} ({whose} results are unaffected)")
