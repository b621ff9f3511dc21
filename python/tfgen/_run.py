"""tfgen.generate and tfgen.check_certificate: the tfgen executable run as a
child process (GiNaC and the CSDP solver stay out of the interpreter), its
files and manifest returned, its errors raised as one-line TfgenError."""
import json
import os
import shutil
import subprocess

KINDS = ("tf", "robust", "lmi", "sos", "strict", "roa")
_VERDICTS = {0: "certified", 1: "refuted", 3: "not established"}


class TfgenError(RuntimeError):
    """tfgen exited nonzero: message is its last line of stderr, exit_code its status
    (2 bad input; 1 refuted and 3 not established for the certifying commands)."""

    def __init__(self, message, exit_code, command):
        super().__init__("%s (exit %d)" % (message, exit_code))
        self.message, self.exit_code, self.command = message, exit_code, command


def executable(name="tfgen"):
    """The tfgen (or tfsim) executable: $TFGEN_EXE (or $TFSIM_EXE), else the one of
    this build or installation, else the one on $PATH."""
    exe = os.environ.get(name.upper() + "_EXE")
    if exe:
        return exe
    try:
        from . import _paths
        exe = _paths.EXE[name]
        if _paths.RELATIVE:
            exe = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), exe))
        if os.access(exe, os.X_OK):
            return exe
    except ImportError:
        pass
    exe = shutil.which(name)
    if not exe:
        raise TfgenError("tfgen: no %s executable (set %s_EXE or put it on PATH)" % (name, name.upper()), 2, [])
    return exe


def _option(key, value):
    """key=value as command-line words: foo_bar=1.5 → --foo-bar 1.5; True → the flag;
    a dict → NAME=VALUE,...; a list → comma-separated; None or False → nothing."""
    flag = "--" + key.replace("_", "-")
    if value is None or value is False:
        return []
    if value is True:
        return [flag]
    if isinstance(value, dict):
        value = ",".join("%s=%s" % (k, _word(v)) for k, v in value.items())
    elif isinstance(value, (list, tuple)):
        value = ",".join(_word(v) for v in value)
    return [flag, _word(value)]


def _word(v):
    return repr(v) if isinstance(v, float) else str(v)


def run(args):
    """(stdout, stderr, exit code) of tfgen ARGS."""
    cmd = [executable()] + [str(a) for a in args]
    p = subprocess.run(cmd, stdin=subprocess.DEVNULL, capture_output=True, text=True)
    return cmd, p.stdout, p.stderr, p.returncode


def _last_line(text):
    lines = [l for l in text.splitlines() if l.strip()]
    return lines[-1] if lines else "(no message)"


def generate(kind, problem=None, out=".", **options):
    """Runs tfgen for one kind of controller and returns what it wrote.

    kind: 'tf' (tuning functions: n=, rho=, known=...), 'robust' (the same with
    --design robust), or 'lmi', 'sos', 'strict', 'roa' with a problem file.
    options: tfgen's options by name (decay=1, jacobian=True, known={'a0': 0},
    lang='c', ...), see tfgen --help and tfgen KIND --help.
    Returns a dict: kind, command (the argv), out, files (every path written),
    header (the C++ header, or None), manifest_path and manifest (its JSON as
    a dict, or None), certificate (sos: NAME.certificate.json, roa: NAME.roa.json,
    else None), stdout.
    Raises TfgenError with tfgen's one-line message and exit code.
    """
    if kind not in KINDS:
        raise ValueError("tfgen.generate: kind '%s' is not one of %s" % (kind, ", ".join(KINDS)))
    if kind in ("tf", "robust"):
        if problem is not None:
            raise ValueError("tfgen.generate: kind '%s' takes no problem file (n=, rho=, ...)" % kind)
        args = []
        if kind == "robust":
            if options.get("design", "robust") != "robust":
                raise ValueError("tfgen.generate: kind 'robust' and design='%s' contradict" % options["design"])
            options["design"] = "robust"
    else:
        if problem is None:
            raise ValueError("tfgen.generate: kind '%s' needs a problem file" % kind)
        args = [kind, os.fspath(problem)]
    args += ["--out", os.fspath(out)]
    for k, v in options.items():
        args += _option(k, v)
    before = _snapshot(out)
    cmd, stdout, stderr, rc = run(args)
    if rc != 0:
        raise TfgenError(_last_line(stderr), rc, cmd)
    after = _snapshot(out)
    files = sorted(os.path.join(os.path.abspath(out), f) for f, st in after.items() if before.get(f) != st)
    return _written(kind, cmd, os.path.abspath(out), files, stdout)


def _snapshot(out):
    """name → (inode, mtime) of the files in out: tfgen writes every file by
    rename (a new inode), so a file it wrote differs even with the same bytes."""
    try:
        return {e.name: (e.inode(), e.stat().st_mtime_ns) for e in os.scandir(out) if e.is_file()}
    except FileNotFoundError:
        return {}


def _written(kind, cmd, out, files, stdout):
    r = {"kind": kind, "command": cmd, "out": out, "files": files, "header": None,
         "manifest_path": None, "manifest": None, "certificate": None, "stdout": stdout}
    for f in files:
        if f.endswith(".roa.json") or f.endswith(".certificate.json"):
            r["certificate"] = f
    for f in files:  # the controller's header (tfgen roa: the monitor NAME_roa.hpp)
        if f.endswith(".hpp") and not f.endswith(("_step.hpp", "_plant.hpp")) and "_sens_" not in f:
            r["header"] = f
            break
    if r["header"] and os.path.splitext(r["header"])[0] + ".json" in files:
        r["manifest_path"] = os.path.splitext(r["header"])[0] + ".json"
    if r["manifest_path"]:
        with open(r["manifest_path"], encoding="utf-8") as fh:
            r["manifest"] = json.load(fh)
    return r


class Verdict:
    """What a certificate check concluded, as the command line gives it:
    verdict ('certified', 'refuted', 'not established'), exit_code (0, 1, 3),
    message (tfgen's line), command (the argv)."""

    def __init__(self, verdict, exit_code, message, command):
        self.verdict, self.exit_code, self.message, self.command = verdict, exit_code, message, command

    @property
    def certified(self):
        return self.exit_code == 0

    def __bool__(self):
        return self.certified

    def __repr__(self):
        return "Verdict(%r, exit %d: %s)" % (self.verdict, self.exit_code, self.message)


def check_certificate(path, problem=None):
    """Re-checks a certificate without the solver: NAME.roa.json (tfgen roa
    --certificate) or NAME.certificate.json (tfgen sos --certificate); with
    problem, also that it is that problem's. Returns a Verdict; bad input
    (an unreadable file, another problem's certificate) raises TfgenError (exit 2)."""
    path = os.fspath(path)
    kind = "roa" if path.endswith(".roa.json") else "sos"
    args = [kind, "--certificate", path]
    if problem is not None:
        args.append(os.fspath(problem))
    cmd, stdout, stderr, rc = run(args)
    if rc not in _VERDICTS:
        raise TfgenError(_last_line(stderr), rc, cmd)
    message = _last_line(stdout) if rc == 0 else _last_line(stderr)
    return Verdict(_VERDICTS[rc], rc, message, cmd)
