"""Asking our own servers whether they accept a scenario, before anything is launched.

Contract: `dem_server validate SCENE` / `fdm_server validate SCENE` exit 0 when the scene is valid, and exit 2
with a message on stderr whose first line starts with "scenario error:" (naming file, key, value and what is
allowed) when it is not. A server built before it had the subcommand answers with a command-line error (exit 2
without such a line): then the scene is checked when the server starts, and this step says so.
"""
import subprocess

from .errors import EXIT_RUNTIME_FAILURE, EXIT_USAGE_ERROR, OrchestratorError

VALIDATE_TIMEOUT_S = 120.0
SCENARIO_ERROR_PREFIX = "scenario error:"


def validate_with_server(label, command, scene, note):
    """Runs `command validate scene`. Returns normally when the server accepts the scene (or cannot check it,
    after calling note() with a message); raises OrchestratorError carrying the server's message otherwise."""
    try:
        done = subprocess.run(command + ["validate", scene], stdin=subprocess.DEVNULL, capture_output=True,
                              text=True, errors="replace", timeout=VALIDATE_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        raise OrchestratorError(f"{label}: 'validate {scene}' did not answer within {VALIDATE_TIMEOUT_S:g} s",
                                EXIT_RUNTIME_FAILURE) from None
    except OSError as e:
        raise OrchestratorError(f"{label}: cannot run {command[0]}: {e.strerror}") from None
    if done.returncode == 0:
        return
    lines = [line for line in done.stderr.splitlines() if line.strip()]
    if done.returncode == EXIT_USAGE_ERROR:
        if any(line.startswith(SCENARIO_ERROR_PREFIX) for line in lines):
            raise OrchestratorError("\n".join(lines))
        note(f"{label} cannot validate scenarios (no 'validate' subcommand); it checks {scene} when it starts")
        return
    detail = "\n".join(lines) if lines else "(no message)"
    code = done.returncode if done.returncode in (1, 3) else EXIT_RUNTIME_FAILURE
    raise OrchestratorError(f"{label}: 'validate {scene}' failed with exit code {done.returncode}:\n{detail}", code)
