#!/usr/bin/python3
"""A stand-in for dem_server / fdm_server in the orchestrator tests: it has the fixed server command line
(protocol/SPEC.md section 8), the `validate SCENE` subcommand, the progress lines, --resume, and the behaviour
the orchestrator relies on (the FDM side ends the session with a shutdown on SIGINT; the DEM side ignores
SIGINT; a lost or silent peer is exit 3), over a line-based toy session on TCP or a Unix socket instead of the
binary protocol. The role is --role, or else the program's name (a link named dem_server or fdm_server).

Scenario keys it reads (table [fake]): invalid = ["dem"|"fdm", ...] makes `validate` reject the scene for those
roles; no_validate = true makes it answer `validate` like a server built before that subcommand.
`validate --print-owned-tables` prints the role's tables: dem owns [dem], fdm owns [fdm] and [fake], unless the
environment variable FAKE_OWNED_TABLES holds a JSON object {"dem": [...], "fdm": [...]}, or "old" to answer
like a server built before that flag.
Each run writes its command line to OUT/fake_<role>.argv.json; the FDM side writes OUT/fake_fdm.ready once it
handles SIGINT; a DEM side that gets SIGINT writes OUT/fake_dem.sigint.
"""
import argparse
import json
import os
import signal
import socket
import sys
import time
import tomllib

stop = False


def load_scene(path):
    with open(path, "rb") as f:
        return tomllib.load(f)


def validate(role, scene_path):
    try:
        scene = load_scene(scene_path)
    except (OSError, tomllib.TOMLDecodeError) as e:
        print(f"scenario error: {scene_path}: {e}", file=sys.stderr)
        return 2
    fake = scene.get("fake", {})
    if fake.get("no_validate"):
        print("validate: The following argument was not expected: " + scene_path, file=sys.stderr)
        print("Run with --help for more information.", file=sys.stderr)
        return 2
    if role in fake.get("invalid", []):
        print(f"scenario error: {scene_path}: key 'fake.invalid' = {fake['invalid']!r} rejects the {role} side; "
              "allowed: a list without it", file=sys.stderr)
        return 2
    return 0


DEFAULT_OWNED_TABLES = {"dem": ["dem"], "fdm": ["fdm", "fake"]}


def print_owned_tables(role):
    setting = os.environ.get("FAKE_OWNED_TABLES")
    if setting == "old":
        print("validate: The following argument was not expected: --print-owned-tables", file=sys.stderr)
        return 2
    owned = json.loads(setting) if setting else DEFAULT_OWNED_TABLES
    for name in owned.get(role, []):
        print(name)
    return 0


def open_socket(address, listen, timeout):
    if address.startswith("tcp://"):
        host, port = address[len("tcp://"):].rsplit(":", 1)
        family, target = socket.AF_INET, (host, int(port))
    elif address.startswith("unix://"):
        family, target = socket.AF_UNIX, address[len("unix://"):]
    else:
        print(f"error: fake server supports tcp:// and unix:// only, not {address}", file=sys.stderr)
        sys.exit(2)
    deadline = time.monotonic() + timeout
    if listen:
        server = socket.socket(family, socket.SOCK_STREAM)
        if family == socket.AF_UNIX and os.path.exists(target):
            os.unlink(target)
        server.bind(target)
        server.listen(1)
        server.settimeout(timeout)
        try:
            conn, _ = server.accept()
        except socket.timeout:
            print(f"error: {address}: no peer within {timeout} s", file=sys.stderr)
            sys.exit(3)
        server.close()
        if family == socket.AF_UNIX:
            os.unlink(target)
    else:
        while True:
            conn = socket.socket(family, socket.SOCK_STREAM)
            try:
                conn.connect(target)
                break
            except OSError:
                conn.close()
                if time.monotonic() > deadline:
                    print(f"error: {address}: cannot connect within {timeout} s", file=sys.stderr)
                    sys.exit(3)
                time.sleep(0.05)
    conn.settimeout(timeout)
    return conn.makefile("rw", encoding="utf-8", newline="\n")


def receive(stream, address):
    try:
        line = stream.readline()
    except socket.timeout:
        print(f"error: {address}: timeout: no message within the io-timeout", file=sys.stderr)
        sys.exit(3)
    except OSError as e:
        print(f"error: {address}: {e}", file=sys.stderr)
        sys.exit(3)
    if not line:
        print(f"error: {address}: peer closed the connection", file=sys.stderr)
        sys.exit(3)
    return line.split()


def send(stream, text, address):
    try:
        stream.write(text + "\n")
        stream.flush()
    except OSError as e:
        print(f"error: {address}: {e}", file=sys.stderr)
        sys.exit(3)


def run_dem(o, token):
    def note_sigint(_signum, _frame):
        open(os.path.join(o.out, "fake_dem.sigint"), "w").close()

    signal.signal(signal.SIGINT, note_sigint)
    address = o.listen or o.connect
    stream = open_socket(address, bool(o.listen), o.io_timeout)
    words = receive(stream, address)
    if words[:1] != ["hello"] or words[1:] != [token]:
        print("error: bad token", file=sys.stderr)
        return 3
    send(stream, "welcome", address)
    while True:
        words = receive(stream, address)
        if words[0] == "shutdown":
            send(stream, "ack", address)
            print(f"fake dem: session ended ({words[1]})", file=sys.stderr)
            return 0
        send(stream, f"ok {words[1]}", address)


def run_fdm(o, token):
    def request_stop(_signum, _frame):
        global stop
        stop = True

    signal.signal(signal.SIGINT, request_stop)
    open(os.path.join(o.out, "fake_fdm.ready"), "w").close()  # Ctrl-C is handled from here on
    address = o.listen or o.connect
    stream = open_socket(address, bool(o.listen), o.io_timeout)
    send(stream, f"hello {token}", address)
    if receive(stream, address) != ["welcome"]:
        return 3
    target = 0.005
    completed = 0
    for cycle in range(1, o.cycles + 1):
        if stop:
            break
        send(stream, f"cycle {cycle}", address)
        if receive(stream, address) != ["ok", str(cycle)]:
            return 3
        if o.progress and cycle % o.progress == 0:
            print(json.dumps({"event": "progress", "cycle": cycle, "settlement": target * cycle / o.cycles,
                              "target": target, "stress_total": 1000.0 * cycle}), flush=True)
        completed = cycle
        time.sleep(o.cycle_time)
    reason = "interrupted" if stop else "complete"
    send(stream, f"shutdown {reason}", address)
    if receive(stream, address) != ["ack"]:
        return 3
    if o.progress and not stop:
        print(json.dumps({"event": "done", "cycle": o.cycles, "settlement": target}), flush=True)
    print(f"fake fdm: {reason} after cycle {completed}", flush=True)
    return 0


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--role", choices=("dem", "fdm"))
    p.add_argument("--listen")
    p.add_argument("--connect")
    p.add_argument("--token-file", default="")
    p.add_argument("--io-timeout", type=float, default=30.0)
    p.add_argument("--scene")
    p.add_argument("--out", default=".")
    p.add_argument("--resume", action="store_true")
    p.add_argument("--cycles", type=int, default=20)
    p.add_argument("--cycle-time", type=float, default=0.01)
    p.add_argument("--progress", type=int, default=0, help="a progress line every N cycles (FDM side)")
    p.add_argument("--ignore-lost-peer", action="store_true",
                   help="keep running (sleeping) when the session fails, as a hung server would")
    p.add_argument("--print-owned-tables", action="store_true")
    p.add_argument("rest", nargs="*")
    o = p.parse_args()
    role = o.role or ("dem" if "dem" in os.path.basename(sys.argv[0]) else "fdm")
    if o.rest[:1] == ["validate"] and o.print_owned_tables and len(o.rest) == 1:
        return print_owned_tables(role)
    if o.rest[:1] == ["validate"]:
        if len(o.rest) != 2:
            print("usage: validate SCENE", file=sys.stderr)
            return 2
        return validate(role, o.rest[1])
    if o.rest:
        print(f"error: unexpected arguments {o.rest}", file=sys.stderr)
        return 2
    with open(os.path.join(o.out, f"fake_{role}.argv.json"), "w", encoding="utf-8") as f:
        json.dump(sys.argv, f)
    token = ""
    if o.token_file:
        with open(o.token_file, encoding="utf-8") as f:
            token = f.readline().strip()
    try:
        return run_dem(o, token) if role == "dem" else run_fdm(o, token)
    except SystemExit as e:
        if o.ignore_lost_peer and e.code == 3:
            signal.signal(signal.SIGINT, signal.SIG_IGN)
            while True:
                time.sleep(1.0)
        raise


if __name__ == "__main__":
    sys.exit(main())
