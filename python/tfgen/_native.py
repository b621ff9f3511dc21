"""The C interface of libtfgen_python.so (python/native.cpp), through ctypes."""
import ctypes
import os

_LIB = None


def lib():
    """The shared object beside this file, loaded once, with its signatures."""
    global _LIB
    if _LIB is None:
        path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "libtfgen_python.so")
        if not os.path.exists(path):
            raise ImportError("tfgen: no %s (build the target tfgen_python)" % path)
        so = ctypes.CDLL(path)  # ctypes.CDLL releases the GIL during every call
        c_p, c_int, c_ll, c_dp = ctypes.c_void_p, ctypes.c_int, ctypes.c_longlong, ctypes.POINTER(ctypes.c_double)
        so.tfgen_py_load.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p,
                                     ctypes.POINTER(c_p), ctypes.c_char_p, c_int]
        so.tfgen_py_load.restype = c_int
        so.tfgen_py_sizes.argtypes = [c_p, ctypes.POINTER(c_int)]
        so.tfgen_py_sizes.restype = None
        so.tfgen_py_slot.argtypes = [c_p, c_int, c_int]
        so.tfgen_py_slot.restype = ctypes.c_char_p
        so.tfgen_py_info.argtypes = [c_p, c_int]
        so.tfgen_py_info.restype = ctypes.c_char_p
        for fn in (so.tfgen_py_eval, so.tfgen_py_jacobian):
            fn.argtypes = [c_p, c_dp, c_dp, c_ll, c_ll, c_dp]
            fn.restype = None
        _LIB = so
    return _LIB


def load(header, cache_dir, cxx):
    """(handle, sizes) of the header compiled through the compile cache; ValueError on failure."""
    so = lib()
    handle = ctypes.c_void_p()
    err = ctypes.create_string_buffer(4096)
    rc = so.tfgen_py_load(os.fsencode(header), os.fsencode(cache_dir or ""), os.fsencode(cxx or ""),
                          ctypes.byref(handle), err, len(err))
    if rc != 0:
        raise ValueError("tfgen.load: " + err.value.decode("utf-8", "replace"))
    sizes = (ctypes.c_int * 9)()
    so.tfgen_py_sizes(handle, sizes)
    return handle, list(sizes)


def slot(handle, which, i):
    return lib().tfgen_py_slot(handle, which, i).decode()


def info(handle, which):
    return lib().tfgen_py_info(handle, which).decode()


def _ptr(a):
    return a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))


def eval_batch(handle, x, par, out, n):
    """out (n x N_OUT) = eval at the n rows of x; par has 1 or n rows."""
    lib().tfgen_py_eval(handle, _ptr(x), _ptr(par), par.shape[0], n, _ptr(out))


def jacobian_batch(handle, x, par, jac, n):
    lib().tfgen_py_jacobian(handle, _ptr(x), _ptr(par), par.shape[0], n, _ptr(jac))
