/* evvt_mj.mjmodel._native: the C core (csrc/, no Python) built as a CPython extension so
 * that it is compiled and installed like any extension.  This module defines nothing
 * callable from Python: evvt_mj.mjmodel.native loads the library with ctypes and calls
 * the core's functions (csrc/evvt_core.h). */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

static struct PyModuleDef moddef = {PyModuleDef_HEAD_INIT, "_native",
  "The EVVT model's C core (loaded through ctypes by evvt_mj.mjmodel.native).", -1, NULL};
PyMODINIT_FUNC PyInit__native(void) { return PyModule_Create(&moddef); }
