/* The camera's gather as one C loop: module _mailsim_camera, used by mailsim.camera when it is built.
 *
 * Footprint(grid, columns, table, width, x0, y1, inv_res): one camera's footprint over one floor, made once
 *
 *   grid     complex128[n]  each sample's offset in pixels at heading 0 (col + 1j row), multiples of 2**-10
 *   columns  int64[n]       each sample's column weight (its column coordinate in sixteenths)
 *   table    uint8[rows, 6] the floor table (r, g, b, line cover, office, office id per pixel), row-major
 *   width    the floor's width in pixels
 *   x0, y1   the floor's left and top edges, metres; inv_res its pixels per metre
 *
 * Footprint.sums(x, y, theta) -> ((r, g, b, cover, office, office_id), moment): the gather at one pose
 *
 * The footprint holds its three arrays (their buffers) for its life, so a frame costs no lookup of them.
 * It does what mailsim.camera's numpy path does, operation for operation:
 *
 *   c + 1j d = (round(cos(theta) 2**30) - 1j round(sin(theta) 2**30)) / 2**30     the heading's rotation
 *   ox + 1j oy = (x - x0) inv_res + 1j (y1 - y) inv_res                           the pose's pixel position
 *   pixel = trunc(Im z) * width + trunc(Re z),  z = grid * (c + 1j d) + (ox + 1j oy)
 *
 * Every product of the complex multiply is exact (see Camera.__init__), so its only rounding is the one
 * addition of the offset, and the compiler must not fuse it with a product: this file is built with
 * -ffp-contract=off (setup.py), and the contract pragma below says the same to compilers that honour it.
 * cos and sin are the C library's, which Python's math module calls too; rint rounds half to even, as
 * Python's round() does. The sums are exact integers, as numpy's are.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#pragma STDC FP_CONTRACT OFF

#define ROT_Q 1073741824.0 /* 2**30: the rotation is rounded to multiples of its inverse */

typedef struct {
    PyObject_HEAD
    Py_buffer grid, columns, table;
    Py_ssize_t n, width, rows;
    double x0, y1, inv_res;
    double reach; /* no sample lies farther than this from the pose's pixel, in pixels */
} Footprint;

static int
get(PyObject *obj, Py_buffer *view, Py_ssize_t itemsize, const char *what)
{
    if (PyObject_GetBuffer(obj, view, PyBUF_C_CONTIGUOUS) < 0)
        return -1;
    if (view->len % itemsize != 0) {
        PyErr_Format(PyExc_ValueError, "Footprint: %s is not a whole number of %zd-byte items", what, itemsize);
        PyBuffer_Release(view);
        return -1;
    }
    return 0;
}

static void
Footprint_dealloc(Footprint *self)
{
    if (self->grid.obj != NULL)
        PyBuffer_Release(&self->grid);
    if (self->columns.obj != NULL)
        PyBuffer_Release(&self->columns);
    if (self->table.obj != NULL)
        PyBuffer_Release(&self->table);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static int
Footprint_init(Footprint *self, PyObject *args, PyObject *kwds)
{
    static char *names[] = {"grid", "columns", "table", "width", "x0", "y1", "inv_res", NULL};
    PyObject *grid, *columns, *table;
    Py_ssize_t width;
    double x0, y1, inv_res;
    if (self->grid.obj != NULL) {
        PyErr_SetString(PyExc_TypeError, "Footprint: already made");
        return -1;
    }
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "OOOnddd:Footprint", names, &grid, &columns, &table, &width, &x0,
                                     &y1, &inv_res))
        return -1;
    if (width <= 0) {
        PyErr_SetString(PyExc_ValueError, "Footprint: width must be positive");
        return -1;
    }
    if (get(grid, &self->grid, 2 * sizeof(double), "grid") < 0)
        return -1;
    if (get(columns, &self->columns, sizeof(int64_t), "columns") < 0)
        return -1; /* dealloc releases what was taken */
    if (get(table, &self->table, 6, "table") < 0)
        return -1;
    self->n = self->grid.len / (Py_ssize_t)(2 * sizeof(double));
    if (self->columns.len / (Py_ssize_t)sizeof(int64_t) != self->n) {
        PyErr_SetString(PyExc_ValueError, "Footprint: grid and columns differ in length");
        return -1;
    }
    self->width = width;
    self->rows = self->table.len / 6 / width;
    self->x0 = x0;
    self->y1 = y1;
    self->inv_res = inv_res;
    const double *g = (const double *)self->grid.buf;
    double reach = 0.0;
    for (Py_ssize_t i = 0; i < self->n; i++) {
        double r = hypot(g[2 * i], g[2 * i + 1]);
        if (r > reach)
            reach = r;
    }
    /* |grid * rotation| exceeds |grid| by at most a factor 1 + 2**-29, and the one rounding by an ulp */
    self->reach = reach * (1.0 + 1e-6) + 1.0;
    return 0;
}

static PyObject *
Footprint_sums(Footprint *self, PyObject *const *args, Py_ssize_t nargs)
{
    if (nargs != 3) {
        PyErr_Format(PyExc_TypeError, "Footprint.sums takes 3 arguments (x, y, theta), got %zd", nargs);
        return NULL;
    }
    double x = PyFloat_AsDouble(args[0]), y = PyFloat_AsDouble(args[1]), theta = PyFloat_AsDouble(args[2]);
    if (PyErr_Occurred())
        return NULL;
    if (!isfinite(theta)) { /* as math.cos and math.sin refuse it */
        PyErr_SetString(PyExc_ValueError, "math domain error");
        return NULL;
    }
    /* + 0.0: a rotation rounded to -0 is +0, as Python's round() gives the integer 0 */
    const double c = (rint(cos(theta) * ROT_Q) + 0.0) / ROT_Q;
    const double d = (0.0 - rint(sin(theta) * ROT_Q)) / ROT_Q;
    const double ox = (x - self->x0) * self->inv_res, oy = (self->y1 - y) * self->inv_res;
    const Py_ssize_t n = self->n, width = self->width;
    const double *g = (const double *)self->grid.buf;
    const int64_t *w = (const int64_t *)self->columns.buf;
    const uint8_t *t = (const uint8_t *)self->table.buf;
    const double xmax = (double)width, ymax = (double)self->rows, reach = self->reach;
    int64_t s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, s5 = 0, moment = 0;
    /* Most poses keep every sample well inside the table, a row away from its end: then no sample needs its
     * own check, and each pixel's six bytes can be read as one 8-byte word. */
    const int inside = ox - reach > -1.0 && ox + reach < xmax && oy - reach > -1.0 && oy + reach < ymax - 1.0;
    if (inside && PY_LITTLE_ENDIAN) {
        /* The six channels summed two words at a time: bytes 0, 2, 4 in the 16-bit lanes of one, 1, 3, 5
         * in the other's, emptied into the 64-bit sums before 257 samples of 255 could overflow a lane. */
        const uint64_t lanes = 0x00FF00FF00FF00FFULL;
        for (Py_ssize_t start = 0; start < n; start += 256) {
            const Py_ssize_t stop = n - start < 256 ? n : start + 256;
            uint64_t even = 0, odd = 0;
            for (Py_ssize_t i = start; i < stop; i++) {
                const double a = g[2 * i], b = g[2 * i + 1];
                const double re = a * c - b * d, im = a * d + b * c; /* exact */
                const double px = re + ox, py = im + oy;             /* the one rounding */
                const uint8_t *p = t + 6 * ((Py_ssize_t)py * width + (Py_ssize_t)px);
                uint64_t word;
                memcpy(&word, p, sizeof word);
                even += word & lanes;
                odd += (word >> 8) & lanes;
                moment += w[i] * p[3];
            }
            s0 += (int64_t)(even & 0xFFFF);
            s2 += (int64_t)((even >> 16) & 0xFFFF);
            s4 += (int64_t)((even >> 32) & 0xFFFF);
            s1 += (int64_t)(odd & 0xFFFF);
            s3 += (int64_t)((odd >> 16) & 0xFFFF);
            s5 += (int64_t)((odd >> 32) & 0xFFFF);
        }
    }
    else {
        for (Py_ssize_t i = 0; i < n; i++) {
            const double a = g[2 * i], b = g[2 * i + 1];
            const double re = a * c - b * d, im = a * d + b * c; /* exact */
            const double px = re + ox, py = im + oy;             /* the one rounding */
            if (!(px > -1.0 && px < xmax && py > -1.0 && py < ymax)) { /* truncates into the table */
                PyErr_Format(PyExc_IndexError, "footprint_sums: sample %zd falls off the floor table", i);
                return NULL;
            }
            const uint8_t *p = t + 6 * ((Py_ssize_t)py * width + (Py_ssize_t)px);
            s0 += p[0];
            s1 += p[1];
            s2 += p[2];
            s3 += p[3];
            s4 += p[4];
            s5 += p[5];
            moment += w[i] * p[3];
        }
    }
    PyObject *sums = PyTuple_New(6);
    if (sums == NULL)
        return NULL;
    const int64_t all[6] = {s0, s1, s2, s3, s4, s5};
    for (int k = 0; k < 6; k++) {
        PyObject *value = PyFloat_FromDouble((double)all[k]);
        if (value == NULL) {
            Py_DECREF(sums);
            return NULL;
        }
        PyTuple_SET_ITEM(sums, k, value);
    }
    PyObject *m = PyFloat_FromDouble((double)moment);
    if (m == NULL) {
        Py_DECREF(sums);
        return NULL;
    }
    PyObject *result = PyTuple_New(2);
    if (result == NULL) {
        Py_DECREF(sums);
        Py_DECREF(m);
        return NULL;
    }
    PyTuple_SET_ITEM(result, 0, sums);
    PyTuple_SET_ITEM(result, 1, m);
    return result;
}

static PyMethodDef Footprint_methods[] = {
    {"sums", (PyCFunction)(void (*)(void))Footprint_sums, METH_FASTCALL,
     "sums(x, y, theta) -> ((r, g, b, cover, office, office_id), moment): the gather at one pose."},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject FootprintType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "_mailsim_camera.Footprint",
    .tp_doc = "Footprint(grid, columns, table, width, x0, y1, inv_res): one camera's footprint over one floor.",
    .tp_basicsize = sizeof(Footprint),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)Footprint_init,
    .tp_dealloc = (destructor)Footprint_dealloc,
    .tp_methods = Footprint_methods,
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_mailsim_camera", "mailsim's camera gather, compiled.", -1, NULL,
};

PyMODINIT_FUNC
PyInit__mailsim_camera(void)
{
    if (PyType_Ready(&FootprintType) < 0)
        return NULL;
    PyObject *m = PyModule_Create(&module);
    if (m == NULL)
        return NULL;
    Py_INCREF(&FootprintType);
    if (PyModule_AddObject(m, "Footprint", (PyObject *)&FootprintType) < 0) {
        Py_DECREF(&FootprintType);
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
