#!/usr/bin/env python3
"""Mutation testing for facet (docs/MUTATION.md).

Applies each mutant of tests/mutation/mutants.txt to the working tree, one at a time,
rebuilds incrementally, runs the value tests (everything but the golden snapshots) with
--stop-on-failure, then, only if they all pass, the golden snapshot tests, and classifies
the mutant:

  value        a value test failed (the first one that failed is recorded)
  golden-only  the value tests passed, a golden snapshot test failed
  survived     every test passed
  build        caught by the build: the mutated source compiled, but a check the build runs
               failed (the IR verifier while the standard library is generated, or the
               generated code under -Werror): the bug cannot ship
  no-build     the mutated file itself did not compile: a bug of the catalogue, not of the tests
  error        the mutant could not be applied (its original text is not in the file
               exactly once) or the run broke down (a timeout of the build)

The tree is always restored: a try/finally around each mutant, SIGINT/SIGTERM/SIGHUP turned
into an exception, and a pending-restore file in the build folder so that even a run killed
with SIGKILL is repaired by the next start of the script (and by `--list`).

Standard library only.
"""

import argparse
import datetime
import hashlib
import json
import os
import re
import shlex
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
CATALOGUE = os.path.join(HERE, "mutants.txt")
REPORT_MD = os.path.join(HERE, "report.md")
REPORT_JSON = os.path.join(HERE, "report.json")

# Tests whose names say Golden or snapshot are the golden snapshot tests
# (tests/generator/golden_test.cpp); the catalogue check itself is excluded from every run
# (with a mutant applied its original text is, by design, missing).
GOLDEN_RE = "[Gg]olden|[Ss]napshot"
SELF_RE = "^Mutation\\."

FIELDS = ("id", "file", "what", "original", "replacement")


class Interrupted(Exception):
    pass


def unescape(s):
    """`\\n` in a catalogue value is a newline, `\\t` a tab, `\\\\` a backslash."""
    out, i = [], 0
    while i < len(s):
        if s[i] == "\\" and i + 1 < len(s) and s[i + 1] in "nt\\":
            out.append({"n": "\n", "t": "\t", "\\": "\\"}[s[i + 1]])
            i += 2
        else:
            out.append(s[i])
            i += 1
    return "".join(out)


def parse_catalogue(path):
    """Blocks separated by blank lines; `key: value` lines; `#` lines are comments.
    A mutant may have several original/replacement pairs (edits of the same file)."""
    mutants, errors = [], []
    cur, lineno_of = None, {}

    def finish():
        if cur is None:
            return
        missing = [k for k in ("id", "file", "what") if not cur.get(k)]
        if missing or not cur["edits"]:
            errors.append("%s:%d: mutant %r lacks %s" % (
                path, cur["line"], cur.get("id"),
                ", ".join(missing + ([] if cur["edits"] else ["original/replacement"]))))
        mutants.append(cur)

    with open(path, encoding="utf-8") as f:
        for n, raw in enumerate(f, 1):
            line = raw.rstrip("\n")
            if line.startswith("#"):
                continue
            if not line.strip():
                finish()
                cur = None
                continue
            m = re.match(r"^(id|file|what|original|replacement):(?: (.*))?$", line)
            if not m:
                errors.append("%s:%d: expected `key: value`, got %r" % (path, n, line))
                continue
            key, value = m.group(1), m.group(2) or ""
            if cur is None:
                cur = {"line": n, "edits": []}
            if key == "original":
                cur["edits"].append([unescape(value), None])
            elif key == "replacement":
                if not cur["edits"] or cur["edits"][-1][1] is not None:
                    errors.append("%s:%d: replacement without its original" % (path, n))
                else:
                    cur["edits"][-1][1] = unescape(value)
            else:
                if key in cur:
                    errors.append("%s:%d: second %s in one mutant" % (path, n, key))
                cur[key] = value
        finish()
    seen = set()
    for m in mutants:
        for e in m["edits"]:
            if e[1] is None:
                errors.append("%s:%d: original without its replacement in %s" % (
                    path, m["line"], m.get("id")))
        if m.get("id") in seen:
            errors.append("%s:%d: duplicate id %s" % (path, m["line"], m.get("id")))
        seen.add(m.get("id"))
        if m.get("id") and not re.match(r"^[a-z0-9][a-z0-9_.-]*$", m["id"]):
            errors.append("%s:%d: id %r: use lower case, digits, '-', '_', '.'" % (
                path, m["line"], m["id"]))
    return mutants, errors


def check_mutant(m):
    """Problems that keep the mutant from being applied (empty when it applies)."""
    problems = []
    path = os.path.join(ROOT, m["file"])
    if not os.path.isfile(path):
        return ["%s: no such file %s" % (m["id"], m["file"])]
    with open(path, encoding="utf-8") as f:
        text = f.read()
    for k, (orig, repl) in enumerate(m["edits"], 1):
        count = text.count(orig)
        if count != 1:
            problems.append("%s: edit %d: the original text occurs %d times in %s (must be once): %r"
                            % (m["id"], k, count, m["file"], orig[:80]))
        if orig == repl:
            problems.append("%s: edit %d: the replacement equals the original" % (m["id"], k))
    return problems


def apply_mutant(m, text):
    for orig, repl in m["edits"]:
        text = text.replace(orig, repl, 1)
    return text


# --- restoring ---------------------------------------------------------------------------------

def pending_path(build_dir):
    return os.path.join(build_dir, "mutation-pending.json")


def write_atomic(path, text):
    tmp = path + ".mutation-tmp"
    with open(tmp, "w", encoding="utf-8", newline="") as f:
        f.write(text)
    st = os.stat(path) if os.path.exists(path) else None
    os.replace(tmp, path)
    if st:
        os.chmod(path, st.st_mode & 0o7777)


def repair_pending(build_dir):
    """Restores a file left mutated by a killed run. Returns a message or None."""
    p = pending_path(build_dir)
    if not os.path.exists(p):
        return None
    with open(p, encoding="utf-8") as f:
        rec = json.load(f)
    try:
        os.kill(rec.get("pid", 0), 0)
        if rec.get("pid", 0) > 0 and rec["pid"] != os.getpid():
            raise SystemExit("mutation: another run (pid %d) is mutating %s; wait for it or "
                             "stop it" % (rec["pid"], rec["file"]))
    except (ProcessLookupError, PermissionError, OverflowError):
        pass  # that run is gone: repair what it left
    path = os.path.join(ROOT, rec["file"])
    write_atomic(path, rec["text"])
    os.remove(p)
    return "restored %s, left mutated (%s) by an interrupted run" % (rec["file"], rec["id"])


def git_status():
    """`git status --porcelain` of the tree, less the reports this script writes."""
    out = subprocess.run(["git", "status", "--porcelain", "--untracked-files=all"], cwd=ROOT,
                         capture_output=True, text=True).stdout
    mine = ("tests/mutation/report.md", "tests/mutation/report.json")
    return {l for l in out.splitlines() if l and not l[3:].startswith(mine)}


def sha(text):
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


# --- running -----------------------------------------------------------------------------------

def run(cmd, timeout, log):
    """Runs cmd (a list) in ROOT; returns (rc, output, seconds). rc None on timeout."""
    t0 = time.time()
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            start_new_session=True)
    try:
        out, _ = proc.communicate(timeout=timeout)
        rc = proc.returncode
    except (subprocess.TimeoutExpired, Interrupted, KeyboardInterrupt) as e:
        try:
            os.killpg(proc.pid, signal.SIGTERM)
        except ProcessLookupError:
            pass
        try:
            out, _ = proc.communicate(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            out, _ = proc.communicate()
        if not isinstance(e, subprocess.TimeoutExpired):
            raise
        rc = None
    text = out.decode("utf-8", "replace")
    if log:
        with open(log, "a", encoding="utf-8") as f:
            f.write("$ %s\n%s\n" % (" ".join(shlex.quote(c) for c in cmd), text))
    return rc, text, time.time() - t0


FAIL_RE = re.compile(r"Test\s+#\d+:\s+(\S+).*?(\*\*\*(?:Not Run|\w+)|Exception)")
LIST_RE = re.compile(r"^\s*\d+\s+-\s+(\S+).*\((\w[^()]*)\)\s*$", re.M)


def first_failure(output):
    """The first failed test in ctest's output (its name and how it failed)."""
    for line in output.splitlines():
        m = FAIL_RE.search(line)
        # A skipped or disabled test has not caught anything.
        if m and "Passed" not in line and "Skipped" not in line and "(Disabled)" not in line:
            return m.group(1), m.group(2).strip("*")
    m = LIST_RE.search(output.split("The following tests FAILED:")[-1]) \
        if "The following tests FAILED:" in output else None
    if m:
        return m.group(1), m.group(2)
    return None, None


def ctest_count(output):
    m = re.search(r"tests passed, (\d+) tests failed out of (\d+)", output)
    return int(m.group(2)) if m else None


CAUGHT = []  # (file, test) of every mutant caught by a value test so far, in order


def catchers(path, limit=8):
    """Tests that caught earlier mutants: those of the same file first, then the others by
    how often they caught one."""
    same = [t for f, t in reversed(CAUGHT) if f == path]
    counts = {}
    for _, t in CAUGHT:
        counts[t] = counts.get(t, 0) + 1
    others = sorted(counts, key=lambda t: -counts[t])
    out = []
    for t in same + others:
        if t not in out and not t.startswith("("):
            out.append(t)
    return out[:limit]


def own_file_fails(path, errs):
    """True when an error names the mutated file itself (the mutant does not compile: a
    catalogue bug); errors only in generated files or in a generator step are the build's
    own checks catching the mutant."""
    return any(path in l or os.path.basename(path) + ":" in l for l in errs)


def build_check(errs):
    text = "\n".join(errs)
    if "IR verifier" in text:
        return "(IR verifier)"
    if "-Werror" in text or "error:" in text:
        return "(generated code under -Werror)"
    return "(build step)"


def classify(m, args, log):
    res = {"id": m["id"], "file": m["file"], "what": m["what"], "verdict": None,
           "caught_by": None, "how": None, "build_s": 0.0, "value_s": 0.0, "golden_s": 0.0}
    build = ["cmake", "--build", args.build_dir]
    if args.build_jobs:
        build += ["-j", str(args.build_jobs)]
    rc, out, secs = run(build, args.build_timeout, log)
    res["build_s"] = round(secs, 1)
    if rc != 0:
        errs = [l for l in out.splitlines() if "error" in l.lower()]
        res["detail"] = "\n".join(errs[:5])[:800]
        if rc is None:
            res["verdict"], res["how"] = "error", "build timed out"
        elif own_file_fails(m["file"], errs):
            res["verdict"], res["how"] = "no-build", "does not build (catalogue bug)"
        else:
            res["verdict"], res["caught_by"] = "build", build_check(errs)
            res["how"] = "caught by the build"
        return res
    base = ["ctest", "--test-dir", args.build_dir, "-j", str(args.jobs), "--timeout",
            str(args.test_timeout), "--no-tests=error"]
    # First the value tests that caught earlier mutants (of this file first): most mutants
    # are caught in seconds instead of a whole suite. Then, if they pass, every value test.
    first = catchers(m["file"])
    if first:
        regex = "^(" + "|".join(re.escape(n) for n in first) + ")$"
        rc, out, secs = run(base + ["-R", regex, "-E", GOLDEN_RE + "|" + SELF_RE,
                                    "--stop-on-failure"], args.suite_timeout, log)
        res["value_s"] += round(secs, 1)
        if rc is not None and rc != 0:
            name, how = first_failure(out)
            if name:
                res["verdict"], res["caught_by"], res["how"] = "value", name, how
                return res
    rc, out, secs = run(base + ["-E", GOLDEN_RE + "|" + SELF_RE, "--stop-on-failure"],
                        args.suite_timeout, log)
    res["value_s"] = round(res["value_s"] + secs, 1)
    if rc is None:
        res["verdict"], res["how"], res["caught_by"] = "value", "suite timed out", "(suite timeout)"
        return res
    if rc != 0:
        name, how = first_failure(out)
        res["verdict"], res["caught_by"], res["how"] = "value", name or "(ctest failed)", how
        return res
    rc, out, secs = run(base + ["-R", GOLDEN_RE], args.suite_timeout, log)
    res["golden_s"] = round(secs, 1)
    if rc is None or rc != 0:
        name, how = first_failure(out)
        res["verdict"], res["caught_by"] = "golden-only", name or "(golden timeout)"
        res["how"] = how or ("timeout" if rc is None else None)
        return res
    res["verdict"] = "survived"
    return res


def mutate_and_classify(m, args, log):
    path = os.path.join(ROOT, m["file"])
    with open(path, encoding="utf-8", newline="") as f:
        original = f.read()
    pend = pending_path(args.build_dir)
    with open(pend + ".tmp", "w", encoding="utf-8") as f:
        json.dump({"id": m["id"], "file": m["file"], "pid": os.getpid(), "text": original}, f)
    os.replace(pend + ".tmp", pend)
    t0 = time.time()
    try:
        write_atomic(path, apply_mutant(m, original))
        res = classify(m, args, log)
    finally:
        write_atomic(path, original)
        os.remove(pend)
    with open(path, encoding="utf-8", newline="") as f:
        if sha(f.read()) != sha(original):
            raise SystemExit("mutation: FAILED to restore %s" % m["file"])
    res["total_s"] = round(time.time() - t0, 1)
    return res


# --- reports -----------------------------------------------------------------------------------

VERDICT_WORDS = {"value": "caught (value test)", "build": "caught by the build",
                 "golden-only": "golden only",
                 "survived": "**survived**", "no-build": "does not build (catalogue bug)",
                 "error": "error", None: "not run"}


def summary_line(results):
    n = len(results)
    c = {k: sum(1 for r in results if r.get("verdict") == k)
         for k in ("value", "build", "golden-only", "survived", "no-build", "error")}
    line = "%d mutants: %d caught by value tests, %d by the build, %d golden only, %d survived" % (
        n, c["value"], c["build"], c["golden-only"], c["survived"])
    extra = []
    if c["no-build"]:
        extra.append("%d do not build (catalogue bugs)" % c["no-build"])
    if c["error"]:
        extra.append("%d errors" % c["error"])
    notrun = sum(1 for r in results if not r.get("verdict"))
    if notrun:
        extra.append("%d not run" % notrun)
    return line + ("; " + ", ".join(extra) if extra else "")


def md_cell(s):
    return (s or "").replace("|", "\\|").replace("\n", " ")


def write_reports(catalogue, done, meta):
    results = []
    for m in catalogue:
        r = done.get(m["id"])
        if r is None or r.get("file") != m["file"]:
            r = {"id": m["id"], "file": m["file"], "what": m["what"], "verdict": None}
        else:
            r = dict(r, what=m["what"])
        results.append(r)
    summary = summary_line(results)
    data = {"summary": summary, "meta": meta, "results": results}
    tmp = REPORT_JSON + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(data, f, indent=1)
        f.write("\n")
    os.replace(tmp, REPORT_JSON)
    lines = ["# Mutation report", "",
             "Generated by `tests/mutation/run.sh` (docs/MUTATION.md); do not edit by hand.", "",
             "**" + summary + "**", ""]
    for k in ("started", "finished", "host", "commit", "build_dir", "jobs", "wall_s", "note"):
        if meta.get(k) not in (None, ""):
            lines.append("- %s: %s" % (k.replace("_", " "), meta[k]))
    timed = [r for r in results if r.get("total_s")]
    if timed:
        tot = sum(r["total_s"] for r in timed)
        lines.append("- time per mutant: mean %.0f s, max %.0f s, sum %.0f s over %d mutants"
                     % (tot / len(timed), max(r["total_s"] for r in timed), tot, len(timed)))
    lines += ["", "| id | where | what | verdict | first test that caught it | s |",
              "|---|---|---|---|---|---|"]
    for r in results:
        caught = r.get("caught_by") or ""
        if r.get("how") and r.get("verdict") in ("value", "build", "golden-only", "no-build",
                                                  "error"):
            caught = (caught + " (" + r["how"] + ")").strip()
        lines.append("| %s | %s | %s | %s | %s | %s |" % (
            md_cell(r["id"]), md_cell(r["file"]), md_cell(r["what"]),
            VERDICT_WORDS.get(r.get("verdict"), r.get("verdict")), md_cell(caught),
            "%.0f" % r["total_s"] if r.get("total_s") else ""))
    surv = [r for r in results if r.get("verdict") == "survived"]
    if surv:
        lines += ["", "## Survivors", ""]
        lines += ["- `%s` (%s): %s" % (r["id"], r["file"], r["what"]) for r in surv]
    tmp = REPORT_MD + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, REPORT_MD)
    return summary


def load_done():
    try:
        with open(REPORT_JSON, encoding="utf-8") as f:
            return {r["id"]: r for r in json.load(f).get("results", []) if r.get("verdict")}
    except (OSError, ValueError):
        return {}


# --- main --------------------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(prog="tests/mutation/run.sh", description=__doc__.split("\n")[0])
    ap.add_argument("--list", action="store_true",
                    help="list the catalogue and check it (every original text occurs exactly "
                         "once in its file); exit 1 if it does not")
    ap.add_argument("--only", default="", help="run only these ids (comma separated), in the "
                    "order given; their results replace theirs in an existing report, the "
                    "others are kept")
    ap.add_argument("--resume", action="store_true",
                    help="skip the mutants that already have a verdict in report.json")
    ap.add_argument("--jobs", type=int, default=2, help="ctest -j (default 2)")
    ap.add_argument("--build-jobs", type=int, default=0, help="cmake --build -j (default: ninja's)")
    ap.add_argument("--build-dir", default=os.path.join(ROOT, "build-mutation"),
                    help="build folder (default build-mutation; configured if missing)")
    ap.add_argument("--test-timeout", type=int, default=600, help="ctest --timeout per test")
    ap.add_argument("--suite-timeout", type=int, default=3600, help="limit for one ctest run")
    ap.add_argument("--build-timeout", type=int, default=3600, help="limit for one build")
    ap.add_argument("--skip-baseline", action="store_true",
                    help="do not first check that the unmutated tree builds and passes")
    ap.add_argument("--catalogue", default=CATALOGUE)
    args = ap.parse_args()
    args.build_dir = os.path.abspath(args.build_dir)

    # A golden test told to update its snapshots would hide every mutant it sees.
    os.environ.pop("FACET_UPDATE_GOLDEN", None)
    for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(s, lambda signum, frame: (_ for _ in ()).throw(Interrupted(signum)))

    if os.path.isdir(args.build_dir) and not args.list:
        msg = repair_pending(args.build_dir)
        if msg:
            print("mutation: " + msg)

    catalogue, errors = parse_catalogue(args.catalogue)
    for m in catalogue:
        if m.get("file") and m["edits"]:
            errors += check_mutant(m)
    if args.list:
        for m in catalogue:
            print("%-28s %-42s %s" % (m.get("id"), m.get("file"), m.get("what")))
        files = sorted({m.get("file") for m in catalogue})
        print("%d mutants in %d files" % (len(catalogue), len(files)))
        for e in errors:
            print("catalogue error: " + e, file=sys.stderr)
        return 1 if errors else 0
    if errors:
        for e in errors:
            print("catalogue error: " + e, file=sys.stderr)
        return 1

    todo = catalogue
    if args.only:
        ids = [i.strip() for i in args.only.split(",") if i.strip()]
        unknown = [i for i in ids if i not in {m["id"] for m in catalogue}]
        if unknown:
            print("mutation: unknown id(s): " + ", ".join(unknown), file=sys.stderr)
            return 2
        by_id = {m["id"]: m for m in catalogue}
        todo = [by_id[i] for i in dict.fromkeys(ids)]  # in the order given
    done = load_done()
    for r in done.values():
        if r.get("verdict") == "value" and r.get("caught_by"):
            CAUGHT.append((r["file"], r["caught_by"]))
    if args.resume:
        todo = [m for m in todo if m["id"] not in done]

    # Configured every run (cheap when nothing changed). FACET_QUICK_BOUNDS: the standard
    # library's compiled bounds as one clone at -O1, the same values; a mutant of a term or of
    # the bounds header regenerates that 0.7 MB file, which at -O3 with three clones takes
    # 10 minutes or more on 2 cores.
    print("mutation: configuring %s" % args.build_dir, flush=True)
    cfg = ["cmake", "-S", ROOT, "-B", args.build_dir, "-G", "Ninja",
           "-DCMAKE_CXX_COMPILER_LAUNCHER=ccache", "-DFACET_QUICK_BOUNDS=ON"]
    if subprocess.call(cfg, cwd=ROOT, stdout=subprocess.DEVNULL) != 0:
        return 1
    log = os.path.join(args.build_dir, "mutation.log")
    open(log, "w").close()
    touched = sorted({m["file"] for m in todo})
    before = {f: sha(open(os.path.join(ROOT, f), encoding="utf-8", newline="").read())
              for f in touched}

    status_before = git_status()
    started = datetime.datetime.now(datetime.timezone.utc)
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT,
                            capture_output=True, text=True).stdout.strip()
    meta = {"started": started.strftime("%Y-%m-%d %H:%M UTC"), "host": os.uname().nodename,
            "commit": commit, "build_dir": os.path.relpath(args.build_dir, ROOT),
            "jobs": args.jobs}
    t_all = time.time()
    interrupted = False
    try:
        # The unmutated tree must build and pass, or every verdict would be meaningless.
        print("mutation: building and testing the unmutated tree", flush=True)
        rc, out, secs = run(["cmake", "--build", args.build_dir], args.build_timeout, log)
        if rc != 0:
            print(out[-3000:])
            print("mutation: the unmutated tree does not build", file=sys.stderr)
            return 1
        rc, out, secs2 = 0, "", 0.0
        if not args.skip_baseline:
            rc, out, secs2 = run(["ctest", "--test-dir", args.build_dir, "-j", str(args.jobs),
                                  "-E", SELF_RE, "--timeout", str(args.test_timeout)],
                                 args.suite_timeout, log)
        if rc != 0:
            print(out[-3000:])
            print("mutation: the unmutated tree fails its tests; fix that first", file=sys.stderr)
            return 1
        meta["baseline_s"] = round(secs + secs2, 1)
        if args.skip_baseline:
            meta["note"] = "baseline tests skipped (--skip-baseline)"
            print("mutation: built; baseline tests skipped; %d mutants to run" % len(todo),
                  flush=True)
        else:
            print("mutation: baseline ok (%d tests, %.0f s); %d mutants to run" % (
                ctest_count(out) or 0, secs + secs2, len(todo)), flush=True)
        for k, m in enumerate(todo, 1):
            print("[%d/%d] %-28s " % (k, len(todo), m["id"]), end="", flush=True)
            res = mutate_and_classify(m, args, log)
            done[m["id"]] = res
            if res["verdict"] == "value" and res.get("caught_by"):
                CAUGHT.append((m["file"], res["caught_by"]))
            print("%-12s %-50s %5.0f s" % (res["verdict"], res.get("caught_by") or "",
                                           res["total_s"]), flush=True)
            meta["wall_s"] = round(time.time() - t_all)
            write_reports(catalogue, done, meta)
    except (Interrupted, KeyboardInterrupt):
        interrupted = True
        print("\nmutation: interrupted; the tree is restored", flush=True)
    finally:
        # Verify: every file the run touched is byte for byte what it was before.
        for f in touched:
            now = sha(open(os.path.join(ROOT, f), encoding="utf-8", newline="").read())
            if now != before[f]:
                print("mutation: %s differs from before the run!" % f, file=sys.stderr)
        status_after = git_status()
        if status_after != status_before:
            print("mutation: WARNING: git status changed during the run:\n  before: %s\n  "
                  "after:  %s" % (sorted(status_before), sorted(status_after)), file=sys.stderr)
        else:
            print("mutation: git status is as before the run (every mutated file restored)")
    finished = datetime.datetime.now(datetime.timezone.utc)
    meta["finished"] = finished.strftime("%Y-%m-%d %H:%M UTC")
    meta["wall_s"] = round(time.time() - t_all)
    if interrupted:
        meta["note"] = ((meta.get("note") or "") + "; interrupted, rerun with --resume").lstrip("; ")
    summary = write_reports(catalogue, done, meta)
    # Leave the build folder matching the restored tree (ccache makes this cheap).
    if not interrupted:
        run(["cmake", "--build", args.build_dir], args.build_timeout, log)
    print(summary)
    print("run time: %.0f s (%s to %s); report: %s" % (
        meta["wall_s"], meta["started"], meta["finished"], os.path.relpath(REPORT_MD, ROOT)))
    return 130 if interrupted else 0


if __name__ == "__main__":
    sys.exit(main())
