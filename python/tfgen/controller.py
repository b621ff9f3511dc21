"""tfgen.load(header): a generated controller compiled through the runtime's
compile cache, evaluated over many points in one call (the loop in C++)."""
import json
import os

import numpy as np

from . import _native


def _as_doubles(what, a):
    """a as a C-contiguous float64 array; ValueError for any other dtype (no silent cast)."""
    if not isinstance(a, np.ndarray):
        try:
            a = np.asarray(a)
        except Exception as e:  # ragged lists and the like
            raise ValueError("%s: not an array (%s)" % (what, str(e).splitlines()[0])) from None
    if a.dtype != np.float64:
        raise ValueError("%s: dtype %s, expected float64" % (what, a.dtype))
    return a if a.flags.c_contiguous else a.copy(order="C")


class Controller:
    """A compiled controller: the slots of its header and a vectorised eval/jacobian.

    in_names, par_names, out_names: the slot names in slot order;
    manifest: the manifest NAME.json beside the header, as a dict;
    name, header, so_path, cache_key, cache_hit, compile_command, has_jacobian.
    """

    def __init__(self, header, cache_dir=None, cxx=None):
        self.header = os.path.abspath(header)
        if not os.path.isfile(self.header):
            raise ValueError("tfgen.load: cannot read header %s" % header)
        man = os.path.splitext(self.header)[0] + ".json"
        if not os.path.exists(man):
            raise ValueError("tfgen.load: no manifest %s beside the header" % man)
        try:
            with open(man, encoding="utf-8") as f:
                self.manifest = json.load(f)
        except (OSError, ValueError):
            raise ValueError("tfgen.load: manifest %s is not valid JSON" % man) from None
        self._h, s = _native.load(self.header, cache_dir, cxx)
        self.n_in, self.n_par, self.n_out = s[0], s[1], s[2]
        self.has_jacobian, self.cache_hit = bool(s[3]), bool(s[4])
        self.in_names = tuple(_native.slot(self._h, 0, i) for i in range(self.n_in))
        self.par_names = tuple(_native.slot(self._h, 1, i) for i in range(self.n_par))
        self.out_names = tuple(_native.slot(self._h, 2, i) for i in range(self.n_out))
        self.name, self.so_path, self.cache_key, self.compile_command = (_native.info(self._h, k) for k in range(4))

    def __repr__(self):
        return "<tfgen.Controller %s: %d in, %d par, %d out%s>" % (
            self.name, self.n_in, self.n_par, self.n_out, ", jacobian" if self.has_jacobian else "")

    def _args(self, fn, x, par):
        """x as (N, N_IN), par as (1 or N, N_PAR), and whether x was one point."""
        x = _as_doubles("%s: x" % fn, x)
        single = x.ndim == 1
        if single:
            x = x.reshape(1, -1)
        if x.ndim != 2 or x.shape[1] != self.n_in:
            raise ValueError("%s: x has shape %s, expected (N, %d) or (%d,) (the inputs of %s)" % (
                fn, x.shape if not single else (x.shape[1],), self.n_in, self.n_in, self.name))
        if par is None:
            if self.n_par:
                raise ValueError("%s: par missing (%d parameters of %s)" % (fn, self.n_par, self.name))
            par = np.zeros((1, 0))
        par = _as_doubles("%s: par" % fn, par)
        if par.ndim == 1:
            par = par.reshape(1, -1)
        if par.ndim != 2 or par.shape[1] != self.n_par or par.shape[0] not in (1, x.shape[0]):
            raise ValueError("%s: par has shape %s, expected (%d,) or (%d, %d) (the parameters of %s)" % (
                fn, par.shape, self.n_par, x.shape[0], self.n_par, self.name))
        if self.n_par == 0:
            par = np.zeros((1, 1))  # a valid pointer; nothing is read
        return x, par, single

    def _out(self, fn, out, shape):
        """A new array of the shape, or out when it is one (float64, C-contiguous, that shape)."""
        if out is None:
            return np.empty(shape)
        if not isinstance(out, np.ndarray) or out.dtype != np.float64 or out.shape != shape or not out.flags.c_contiguous \
                or not out.flags.writeable:
            raise ValueError("%s: out must be a writeable C-contiguous float64 array of shape %s, got %s" % (
                fn, shape, "%s %s" % (out.dtype, out.shape) if isinstance(out, np.ndarray) else type(out).__name__))
        return out

    def eval(self, x, par=None, out=None):
        """out[p] = eval(x[p], par[p] or par): x (N, N_IN) → (N, N_OUT); x (N_IN,) → (N_OUT,).
        out: an array of that shape to write into (no allocation), returned."""
        x, par, single = self._args("eval", x, par)
        res = self._out("eval", out, (self.n_out,) if single else (x.shape[0], self.n_out))
        _native.eval_batch(self._h, x, par, res, x.shape[0])
        return res

    def jacobian(self, x, par=None, out=None):
        """d out / d in: x (N, N_IN) → (N, N_OUT, N_IN); x (N_IN,) → (N_OUT, N_IN).
        out: an array of that shape to write into, returned."""
        if not self.has_jacobian:
            raise ValueError("jacobian: %s has no jacobian (generate it with jacobian=True, tfgen --jacobian)" % self.name)
        x, par, single = self._args("jacobian", x, par)
        shape = (self.n_out, self.n_in) if single else (x.shape[0], self.n_out, self.n_in)
        res = self._out("jacobian", out, shape)
        _native.jacobian_batch(self._h, x, par, res, x.shape[0])
        return res

    def slot(self, kind, name):
        """Index of a slot by name: kind 'in', 'par' or 'out'."""
        names = {"in": self.in_names, "par": self.par_names, "out": self.out_names}[kind]
        try:
            return names.index(name)
        except ValueError:
            raise ValueError("%s has no %s slot '%s'" % (self.name, kind, name)) from None


def load(header, cache_dir=None, cxx=None):
    """The controller of a generated header, compiled (or found) in the compile cache.

    cache_dir: default $TFGEN_CACHE_DIR, else $XDG_CACHE_HOME/tfgen or ~/.cache/tfgen;
    cxx: default $TFGEN_CXX, else $CXX, else the runtime's choice.
    ValueError (one line) for a missing or unreadable header, a manifest that
    describes another controller, or a compiler failure.
    """
    return Controller(header, cache_dir, cxx)
