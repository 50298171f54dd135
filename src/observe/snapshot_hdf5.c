/* Snapshot writer "hdf5" (include/snapoff/snapshot.h; docs/observers.md,
 * "HDF5 snapshots"): PREFIX.h5, the full fields of every snapshot on the
 * whole interface, written in parallel through PetscViewerHDF5 (each rank
 * writes its rows; no rank gathers a field), and PREFIX.xmf, an XDMF index of
 * them that ParaView opens as a time series.
 *
 * PREFIX.h5:
 *   /                 attributes: program, version, git_hash, command_line
 *                     (the provenance of the CSV header), the scene (geometry,
 *                     czm, rheology, dim, nside, N, L, dx, dA, R0, E0, E1,
 *                     E_relaxed, E_instant, tau, dgamma, gc, vp, z0),
 *                     internal_variables m, and at the end snapshots (their
 *                     number; the groups are listed in PREFIX.xmf);
 *   /grid/h           the tip profile h [length]; /grid/x (line: x [length])
 *                     or /grid/r (2-D: distance from the tip axis [length]);
 *   /snapshots/NAME   one group per snapshot, NAME = t0, step_00000010 (every
 *                     N-th accepted step), tmax, rup; datasets u, g [length],
 *                     sigma_int = V'(g) [stress], w_1 .. w_m (the rheology's
 *                     internal variables, as many as it has, in the form of
 *                     include/snapoff/rheology.h [length]); attributes t [time],
 *                     d, z [length], F [force: per length on the line, total
 *                     in 2-D; = dA sum sigma_int], step, label.
 * A field is a 1-D dataset of N values on the line, n x n (row iy, column
 * ix; x fast) on the 2-D interface: the Vec is scattered into a layout of
 * whole rows with block size n, which VecView writes as that shape.
 * PREFIX.xmf: a Temporal collection of Uniform grids (in time order), each a
 * 2DCoRectMesh (the line as 1 x N) with ORIGIN_DXDY (-L/2, -L/2), (dx, dx),
 * its attributes DataItems of Format="HDF" pointing into PREFIX.h5 (by its
 * name: the two files go together).
 * Both files go to temporaries (PREFIX.h5.tmpPID, PREFIX.xmf.tmpPID) and are
 * renamed at close, the XDMF index written and synced before either rename;
 * an interrupted or failed run leaves the earlier pair. */
#include <snapoff/snapshot.h>
#include <snapoff/output.h>
#include <snapoff/version.h>
#include <petscviewerhdf5.h>
#if !defined(PETSC_HAVE_HDF5)
#error "snapoff needs PETSc built with HDF5 (Debian's petsc-dev is)"
#endif
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

typedef struct {
  char      name[32]; /* group under /snapshots */
  char      label[8];
  PetscReal t, d, z, F;
  PetscInt  step;
} Entry;

typedef struct {
  char        h5[PETSC_MAX_PATH_LEN + 16], xmf[PETSC_MAX_PATH_LEN + 16], tmp[PETSC_MAX_PATH_LEN + 48];
  PetscViewer v;   /* NULL until the first snapshot */
  Vec         out; /* one field in the row layout (2-D: block size n) */
  VecScatter  sc;  /* model layout -> out */
  Vec         w;   /* an internal variable, model layout */
  Entry      *e;
  PetscInt    n, cap;
} H5Data;

/* Every call into PETSc's HDF5 viewer: an error is reported as the failed
 * write of the file (the HDF5 diagnostics are switched off). */
#define H5Call(d, call)                                                                                                                              \
  do {                                                                                                                                               \
    PetscErrorCode e_ = (call);                                                                                                                      \
    PetscCheck(!e_, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE,                                                                                           \
               "option -pull_snapshots: writing '%s' failed (%s); the earlier file, if any, is left unchanged", (d)->tmp, #call);                    \
  } while (0)

static PetscErrorCode Path_HDF5(const char prefix[], PetscInt k, char path[], size_t len)
{
  static const char *suffix[2] = {".h5", ".xmf"};

  PetscFunctionBegin;
  path[0] = 0;
  if (k < 0 || k >= 2) PetscFunctionReturn(0);
  PetscCheck((size_t)snprintf(path, len, "%s%s", prefix, suffix[k]) < len, PETSC_COMM_SELF, PETSC_ERR_USER,
             "option -pull_snapshots: value '%s' is too long", prefix);
  PetscFunctionReturn(0);
}

/* HDF5 cannot write to a device or a FIFO, and a rename must not replace one */
static PetscErrorCode Check_HDF5(MPI_Comm comm, const char prefix[])
{
  PetscFunctionBegin;
  for (PetscInt k = 0; k < 2; k++) {
    char        path[PETSC_MAX_PATH_LEN + 16];
    struct stat sb;
    PetscCall(Path_HDF5(prefix, k, path, sizeof(path)));
    PetscCheck(stat(path, &sb) != 0 || S_ISREG(sb.st_mode), comm, PETSC_ERR_USER,
               "option -pull_snapshots: '%s' exists and is not a regular file; the hdf5 format writes a temporary file beside it and renames it",
               path);
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode AttrReal(H5Data *d, const char name[], PetscReal v)
{
  PetscFunctionBegin;
  PetscCheck(!PetscIsInfOrNanReal(v), PETSC_COMM_SELF, PETSC_ERR_FP, "refusing to write a non-finite value for HDF5 attribute '%s'", name);
  H5Call(d, PetscViewerHDF5WriteAttribute(d->v, NULL, name, PETSC_REAL, &v));
  PetscFunctionReturn(0);
}

static PetscErrorCode AttrInt(H5Data *d, const char name[], PetscInt v)
{
  PetscFunctionBegin;
  H5Call(d, PetscViewerHDF5WriteAttribute(d->v, NULL, name, PETSC_INT, &v));
  PetscFunctionReturn(0);
}

static PetscErrorCode AttrString(H5Data *d, const char name[], const char v[])
{
  PetscFunctionBegin;
  H5Call(d, PetscViewerHDF5WriteAttribute(d->v, NULL, name, PETSC_STRING, v));
  PetscFunctionReturn(0);
}

/* src (model layout) as dataset name of the current group */
static PetscErrorCode Field(H5Data *d, const char name[], Vec src)
{
  PetscFunctionBegin;
  PetscCall(VecScatterBegin(d->sc, src, d->out, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecScatterEnd(d->sc, src, d->out, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(PetscObjectSetName((PetscObject)d->out, name));
  H5Call(d, VecView(d->out, d->v));
  PetscFunctionReturn(0);
}

/* The temporary file, its provenance and scene attributes, the grid. */
static PetscErrorCode Open(H5Data *d, SnapObsCtx c)
{
  const MPI_Comm   comm = PetscObjectComm((PetscObject)c->m->x);
  SnapModel        m    = c->m;
  const SnapScene *sc   = c->scene;
  PetscInt         nl;

  PetscFunctionBegin;
  PetscCall(SnapTmpReserve(comm, d->h5, d->tmp, sizeof(d->tmp)));
  PetscCheck(H5Eset_auto2(H5E_DEFAULT, NULL, NULL) >= 0, PETSC_COMM_SELF, PETSC_ERR_LIB, "H5Eset_auto2 failed");
  H5Call(d, PetscViewerHDF5Open(comm, d->tmp, FILE_MODE_WRITE, &d->v));
  /* the row layout: whole rows of n points per rank (2-D), so that the block size n gives the n x n shape */
  if (m->dim == 2) {
    PetscInt rows = PETSC_DECIDE, n = m->Nside;
    PetscCall(PetscSplitOwnership(comm, &rows, &n));
    nl = rows * m->Nside;
  } else {
    PetscInt N = m->N;
    nl         = PETSC_DECIDE;
    PetscCall(PetscSplitOwnership(comm, &nl, &N));
  }
  PetscCall(VecCreate(comm, &d->out));
  PetscCall(VecSetSizes(d->out, nl, m->N));
  PetscCall(VecSetBlockSize(d->out, m->dim == 2 ? m->Nside : 1));
  PetscCall(VecSetType(d->out, VECSTANDARD));
  {
    IS       is;
    PetscInt lo, hi;
    PetscCall(VecGetOwnershipRange(d->out, &lo, &hi));
    PetscCall(ISCreateStride(comm, hi - lo, lo, 1, &is)); /* the same global (grid) index in both layouts */
    PetscCall(VecScatterCreate(m->x, is, d->out, is, &d->sc));
    PetscCall(ISDestroy(&is));
  }
  PetscCall(SnapModelCreateVec(m, &d->w));
  /* provenance and scene: attributes of the root group */
  PetscCall(AttrString(d, "program", "snapoff"));
  PetscCall(AttrString(d, "version", SNAPOFF_VERSION));
  PetscCall(AttrString(d, "git_hash", SNAPOFF_GIT_HASH));
  PetscCall(AttrString(d, "command_line", SnapCommandLine()));
  PetscCall(AttrString(d, "geometry", sc->geometry));
  PetscCall(AttrString(d, "czm", sc->czm));
  PetscCall(AttrString(d, "rheology", sc->rheology));
  PetscCall(AttrInt(d, "dim", m->dim));
  PetscCall(AttrInt(d, "nside", m->Nside));
  PetscCall(AttrInt(d, "N", m->N));
  PetscCall(AttrInt(d, "internal_variables", SnapDAENumInternal(c->dae)));
  PetscCall(AttrReal(d, "L", m->L));
  PetscCall(AttrReal(d, "dx", m->dx));
  PetscCall(AttrReal(d, "dA", m->dA));
  PetscCall(AttrReal(d, "R0", sc->R0));
  PetscCall(AttrReal(d, "E0", sc->E0));
  PetscCall(AttrReal(d, "E1", sc->E1));
  PetscCall(AttrReal(d, "E_relaxed", m->rheo->E_relaxed));
  PetscCall(AttrReal(d, "E_instant", m->rheo->E_instant));
  PetscCall(AttrReal(d, "tau", sc->tau));
  PetscCall(AttrReal(d, "dgamma", sc->dgamma));
  PetscCall(AttrReal(d, "gc", m->czm->gc));
  PetscCall(AttrReal(d, "vp", c->vp));
  PetscCall(AttrReal(d, "z0", c->z0));
  H5Call(d, PetscViewerHDF5PushGroup(d->v, "/grid"));
  PetscCall(Field(d, "h", m->h));
  PetscCall(Field(d, m->dim == 2 ? "r" : "x", m->x));
  H5Call(d, PetscViewerHDF5PopGroup(d->v));
  PetscFunctionReturn(0);
}

static PetscErrorCode Write_HDF5(SnapSnapshotWriter w, SnapObsCtx c, const SnapSnapshot *snap)
{
  H5Data  *d = (H5Data *)w->data;
  Entry   *e;
  char     group[64];
  PetscInt nint = SnapDAENumInternal(c->dae);

  PetscFunctionBegin;
  if (!d->v) PetscCall(Open(d, c));
  if (d->n == d->cap) {
    Entry   *ne;
    PetscInt cap = PetscMax(16, 2 * d->cap);
    PetscCall(PetscCalloc1(cap, &ne));
    if (d->n) PetscCall(PetscArraycpy(ne, d->e, d->n));
    PetscCall(PetscFree(d->e));
    d->e   = ne;
    d->cap = cap;
  }
  e = &d->e[d->n++];
  PetscCall(PetscStrncpy(e->label, snap->label, sizeof(e->label)));
  if (!strcmp(snap->label, "step")) snprintf(e->name, sizeof(e->name), "step_%08" PetscInt_FMT, snap->step);
  else PetscCall(PetscStrncpy(e->name, snap->label, sizeof(e->name)));
  e->t    = snap->t;
  e->d    = c->vp * snap->t;
  e->z    = SnapDAEHeight(c->dae, snap->t);
  e->step = snap->step;
  PetscCall(SnapSnapshotFields(c, snap, &e->F));
  snprintf(group, sizeof(group), "/snapshots/%s", e->name);
  H5Call(d, PetscViewerHDF5PushGroup(d->v, group));
  PetscCall(Field(d, "u", c->u));
  PetscCall(Field(d, "g", c->m->g));
  PetscCall(Field(d, "sigma_int", c->m->s));
  for (PetscInt i = 0; i < nint; i++) {
    char name[16];
    snprintf(name, sizeof(name), "w_%" PetscInt_FMT, i + 1);
    PetscCall(SnapSnapshotInternal(c, snap->Y, i, d->w));
    PetscCall(Field(d, name, d->w));
  }
  PetscCall(AttrReal(d, "t", e->t));
  PetscCall(AttrReal(d, "d", e->d));
  PetscCall(AttrReal(d, "z", e->z));
  PetscCall(AttrReal(d, "F", e->F));
  PetscCall(AttrInt(d, "step", e->step));
  PetscCall(AttrString(d, "label", e->label));
  H5Call(d, PetscViewerHDF5PopGroup(d->v));
  PetscFunctionReturn(0);
}

/* ------------------------------------------------------------ XDMF */

typedef struct {
  char  *s;
  size_t n, cap;
} Text;

static PetscErrorCode Appendf(Text *t, const char *fmt, ...)
{
  va_list ap;
  int     k;

  PetscFunctionBegin;
  for (;;) {
    va_start(ap, fmt);
    k = vsnprintf(t->s ? t->s + t->n : NULL, t->s ? t->cap - t->n : 0, fmt, ap);
    va_end(ap);
    PetscCheck(k >= 0, PETSC_COMM_SELF, PETSC_ERR_LIB, "vsnprintf failed");
    if (t->s && t->n + (size_t)k < t->cap) break;
    {
      size_t cap = PetscMax(2 * t->cap, t->n + (size_t)k + 4096);
      char  *ns;
      PetscCall(PetscMalloc1(cap, &ns));
      if (t->n) PetscCall(PetscMemcpy(ns, t->s, t->n));
      ns[t->n] = 0;
      PetscCall(PetscFree(t->s));
      t->s   = ns;
      t->cap = cap;
    }
  }
  t->n += (size_t)k;
  PetscFunctionReturn(0);
}

/* s with the five XML special characters escaped */
static PetscErrorCode AppendEscaped(Text *t, const char *s)
{
  PetscFunctionBegin;
  for (; *s; s++) {
    switch (*s) {
    case '&':
      PetscCall(Appendf(t, "&amp;"));
      break;
    case '<':
      PetscCall(Appendf(t, "&lt;"));
      break;
    case '>':
      PetscCall(Appendf(t, "&gt;"));
      break;
    case '"':
      PetscCall(Appendf(t, "&quot;"));
      break;
    case '\'':
      PetscCall(Appendf(t, "&apos;"));
      break;
    default:
      PetscCall(Appendf(t, "%c", *s));
    }
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode AppendAttribute(Text *t, const char *h5name, const char *dims, const char *name, const char *group)
{
  PetscFunctionBegin;
  PetscCall(Appendf(t, "      <Attribute Name=\"%s\" AttributeType=\"Scalar\" Center=\"Node\">\n", name));
  PetscCall(Appendf(t, "        <DataItem Format=\"HDF\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"%s\">", dims));
  PetscCall(AppendEscaped(t, h5name));
  PetscCall(Appendf(t, ":%s/%s</DataItem>\n      </Attribute>\n", group, name));
  PetscFunctionReturn(0);
}

static PetscErrorCode BuildXDMF(H5Data *d, SnapObsCtx c, Text *t)
{
  SnapModel      m = c->m;
  const char    *h5name, *slash = strrchr(d->h5, '/');
  char           dims[64], topo[64];
  PetscInt      *order;
  const PetscInt nint = SnapDAENumInternal(c->dae);

  PetscFunctionBegin;
  h5name = slash ? slash + 1 : d->h5; /* beside the .xmf */
  if (m->dim == 2) {
    snprintf(dims, sizeof(dims), "%" PetscInt_FMT " %" PetscInt_FMT, m->Nside, m->Nside);
    snprintf(topo, sizeof(topo), "%s", dims);
  } else {
    snprintf(dims, sizeof(dims), "%" PetscInt_FMT, m->N);
    snprintf(topo, sizeof(topo), "1 %" PetscInt_FMT, m->N);
  }
  /* time order (stable: insertion sort on the few snapshots) */
  PetscCall(PetscMalloc1(d->n, &order));
  for (PetscInt i = 0; i < d->n; i++) {
    PetscInt j = i;
    for (; j > 0 && d->e[order[j - 1]].t > d->e[i].t; j--) order[j] = order[j - 1];
    order[j] = i;
  }
  PetscCall(Appendf(t, "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"2.0\">\n  <Domain>\n"));
  PetscCall(Appendf(t, "    <!-- snapoff %s (git %s): fields of -pull_snapshots in ", SNAPOFF_VERSION, SNAPOFF_GIT_HASH));
  PetscCall(AppendEscaped(t, h5name));
  PetscCall(Appendf(t, " (lengths in R0, stresses in E0*, times in tau) -->\n"));
  PetscCall(Appendf(t, "    <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n"));
  for (PetscInt k = 0; k < d->n; k++) {
    const Entry *e = &d->e[order[k]];
    char         group[64];
    snprintf(group, sizeof(group), "/snapshots/%s", e->name);
    PetscCall(Appendf(t, "    <Grid Name=\"%s\" GridType=\"Uniform\">\n", e->name));
    PetscCall(Appendf(t, "      <Time Value=\"%.17g\"/>\n", (double)e->t));
    PetscCall(Appendf(t, "      <Information Name=\"label\" Value=\"%s\"/>\n", e->label));
    PetscCall(Appendf(t, "      <Information Name=\"step\" Value=\"%" PetscInt_FMT "\"/>\n", e->step));
    PetscCall(Appendf(t, "      <Information Name=\"d\" Value=\"%.17g\"/>\n", (double)e->d));
    PetscCall(Appendf(t, "      <Information Name=\"z\" Value=\"%.17g\"/>\n", (double)e->z));
    PetscCall(Appendf(t, "      <Information Name=\"F\" Value=\"%.17g\"/>\n", (double)e->F));
    PetscCall(Appendf(t, "      <Topology TopologyType=\"2DCoRectMesh\" Dimensions=\"%s\"/>\n", topo));
    PetscCall(Appendf(t, "      <Geometry GeometryType=\"ORIGIN_DXDY\">\n"));
    PetscCall(Appendf(t, "        <DataItem Format=\"XML\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"2\">%.17g %.17g</DataItem>\n",
                      (double)(-0.5 * m->L), (double)(-0.5 * m->L)));
    PetscCall(Appendf(t, "        <DataItem Format=\"XML\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"2\">%.17g %.17g</DataItem>\n",
                      (double)m->dx, (double)m->dx));
    PetscCall(Appendf(t, "      </Geometry>\n"));
    PetscCall(AppendAttribute(t, h5name, dims, "u", group));
    PetscCall(AppendAttribute(t, h5name, dims, "g", group));
    PetscCall(AppendAttribute(t, h5name, dims, "sigma_int", group));
    for (PetscInt i = 0; i < nint; i++) {
      char name[16];
      snprintf(name, sizeof(name), "w_%" PetscInt_FMT, i + 1);
      PetscCall(AppendAttribute(t, h5name, dims, name, group));
    }
    PetscCall(AppendAttribute(t, h5name, dims, "h", "/grid"));
    PetscCall(Appendf(t, "    </Grid>\n"));
  }
  PetscCall(Appendf(t, "    </Grid>\n  </Domain>\n</Xdmf>\n"));
  PetscCall(PetscFree(order));
  PetscFunctionReturn(0);
}

static PetscErrorCode Close_HDF5(SnapSnapshotWriter w, SnapObsCtx c, PetscBool publish)
{
  H5Data  *d    = (H5Data *)w->data;
  MPI_Comm comm = PetscObjectComm((PetscObject)c->m->x);
  Text     t    = {NULL, 0, 0};
  char     tmpx[PETSC_MAX_PATH_LEN + 48];

  PetscFunctionBegin;
  if (!d->v) PetscFunctionReturn(0);
  if (publish) PetscCall(AttrInt(d, "snapshots", d->n));
  H5Call(d, PetscViewerDestroy(&d->v)); /* closes the file (collective) */
  if (!publish) {
    PetscCall(SnapTmpDiscard(comm, d->tmp));
    PetscFunctionReturn(0);
  }
  PetscCall(BuildXDMF(d, c, &t));
  PetscCall(SnapTmpReserve(comm, d->xmf, tmpx, sizeof(tmpx)));
  PetscCall(SnapTmpWrite(comm, "-pull_snapshots", tmpx, t.s, t.n));
  PetscCall(PetscFree(t.s));
  PetscCall(SnapTmpPublish(comm, "-pull_snapshots", d->tmp, d->h5));
  PetscCall(SnapTmpPublish(comm, "-pull_snapshots", tmpx, d->xmf));
  PetscFunctionReturn(0);
}

static PetscErrorCode Destroy_HDF5(SnapSnapshotWriter w)
{
  H5Data *d = (H5Data *)w->data;

  PetscFunctionBegin;
  if (d->v) PetscCall(PetscViewerDestroy(&d->v));
  PetscCall(VecScatterDestroy(&d->sc));
  PetscCall(VecDestroy(&d->out));
  PetscCall(VecDestroy(&d->w));
  PetscCall(PetscFree(d->e));
  PetscCall(PetscFree(w->data));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSnapshotWriterCreate_HDF5(SnapSnapshotWriter w)
{
  H5Data *d;

  PetscFunctionBegin;
  PetscCall(PetscNew(&d));
  PetscCall(Path_HDF5(w->prefix, 0, d->h5, sizeof(d->h5)));
  PetscCall(Path_HDF5(w->prefix, 1, d->xmf, sizeof(d->xmf)));
  w->data        = d;
  w->series      = PETSC_TRUE;
  w->ops.path    = Path_HDF5;
  w->ops.check   = Check_HDF5;
  w->ops.write   = Write_HDF5;
  w->ops.close   = Close_HDF5;
  w->ops.destroy = Destroy_HDF5;
  PetscFunctionReturn(0);
}
