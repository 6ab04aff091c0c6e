/* The camera's gather as one C loop: module _mailsim_camera, used by mailsim.camera when it is built.
 *
 * footprint_sums(grid, columns, table, width, c, d, ox, oy) -> ((r, g, b, cover, office, office_id), moment)
 *
 *   grid     complex128[n]  each sample's offset in pixels at heading 0 (col + 1j row), multiples of 2**-10
 *   columns  int64[n]       each sample's column weight (its column coordinate in sixteenths)
 *   table    uint8[rows, 6] the floor table (r, g, b, line cover, office, office id per pixel), row-major
 *   width    the floor's width in pixels
 *   c + 1j d the heading's rotation, multiples of 2**-30; ox + 1j oy the pose's pixel position
 *
 * Each sample's pixel is trunc(Im z) * width + trunc(Re z), z = grid * (c + 1j d) + (ox + 1j oy): the
 * same arithmetic as numpy's complex multiply and add in mailsim.camera. Every product there is exact
 * (see Camera.__init__), so the only rounding is the one addition of the offset, and the compiler must
 * not fuse it with a product: this file is built with -ffp-contract=off (setup.py), and the contract
 * pragma below says the same to compilers that honour it. The sums are exact integers, as numpy's are.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <stdint.h>

#pragma STDC FP_CONTRACT OFF

static int
get(PyObject *obj, Py_buffer *view, Py_ssize_t itemsize, const char *what)
{
    if (PyObject_GetBuffer(obj, view, PyBUF_C_CONTIGUOUS) < 0)
        return -1;
    if (view->len % itemsize != 0) {
        PyErr_Format(PyExc_ValueError, "footprint_sums: %s is not a whole number of %zd-byte items",
                     what, itemsize);
        PyBuffer_Release(view);
        return -1;
    }
    return 0;
}

static PyObject *
footprint_sums(PyObject *module, PyObject *const *args, Py_ssize_t nargs)
{
    (void)module;
    if (nargs != 8) {
        PyErr_Format(PyExc_TypeError, "footprint_sums takes 8 arguments, got %zd", nargs);
        return NULL;
    }
    Py_ssize_t width = PyLong_AsSsize_t(args[3]);
    double c = PyFloat_AsDouble(args[4]), d = PyFloat_AsDouble(args[5]);
    double ox = PyFloat_AsDouble(args[6]), oy = PyFloat_AsDouble(args[7]);
    if (PyErr_Occurred())
        return NULL;
    if (width <= 0) {
        PyErr_SetString(PyExc_ValueError, "footprint_sums: width must be positive");
        return NULL;
    }
    Py_buffer grid, columns, table;
    if (get(args[0], &grid, 2 * sizeof(double), "grid") < 0)
        return NULL;
    if (get(args[1], &columns, sizeof(int64_t), "columns") < 0) {
        PyBuffer_Release(&grid);
        return NULL;
    }
    if (get(args[2], &table, 6, "table") < 0) {
        PyBuffer_Release(&grid);
        PyBuffer_Release(&columns);
        return NULL;
    }
    PyObject *result = NULL;
    Py_ssize_t n = grid.len / (Py_ssize_t)(2 * sizeof(double));
    Py_ssize_t rows = table.len / 6;
    if (columns.len / (Py_ssize_t)sizeof(int64_t) != n) {
        PyErr_SetString(PyExc_ValueError, "footprint_sums: grid and columns differ in length");
        goto done;
    }
    const double *g = (const double *)grid.buf;
    const int64_t *w = (const int64_t *)columns.buf;
    const uint8_t *t = (const uint8_t *)table.buf;
    const double xmax = (double)width, ymax = (double)(rows / width);
    int64_t s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, s5 = 0, moment = 0;
    for (Py_ssize_t i = 0; i < n; i++) {
        const double a = g[2 * i], b = g[2 * i + 1];
        const double re = a * c - b * d, im = a * d + b * c; /* exact */
        const double x = re + ox, y = im + oy;               /* the one rounding */
        if (!(x > -1.0 && x < xmax && y > -1.0 && y < ymax)) { /* truncates into the table */
            PyErr_Format(PyExc_IndexError, "footprint_sums: sample %zd falls off the floor table", i);
            goto done;
        }
        const uint8_t *p = t + 6 * ((Py_ssize_t)y * width + (Py_ssize_t)x);
        s0 += p[0];
        s1 += p[1];
        s2 += p[2];
        s3 += p[3];
        s4 += p[4];
        s5 += p[5];
        moment += w[i] * p[3];
    }
    result = Py_BuildValue("(dddddd)d", (double)s0, (double)s1, (double)s2, (double)s3, (double)s4, (double)s5,
                           (double)moment);
done:
    PyBuffer_Release(&grid);
    PyBuffer_Release(&columns);
    PyBuffer_Release(&table);
    return result;
}

static PyMethodDef methods[] = {
    {"footprint_sums", (PyCFunction)(void (*)(void))footprint_sums, METH_FASTCALL,
     "footprint_sums(grid, columns, table, width, c, d, ox, oy) -> (sums, moment): the camera's gather."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_mailsim_camera", "mailsim's camera gather, compiled.", -1, methods,
};

PyMODINIT_FUNC
PyInit__mailsim_camera(void)
{
    return PyModule_Create(&module);
}
