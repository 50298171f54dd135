#pragma once
/* The geometry's theory values in a run's summary (today only the flat
 * punches have any beyond pulloff_theory; docs/punch.md): the face, and the
 * adiabatic F_p, d_max, W of the periodic cell and of an isolated punch, at
 * a given contact modulus. Curved tips write nothing, so their summaries are
 * unchanged. */
#include <snapoff/model.h>
#include <snapoff/output.h>

/* rho0, the discrete face measure face_area = dA #{h_i = 0} (length in 1-D,
 * area in 2-D) beside the nominal one (2 rho0, pi rho0^2), and 2 dgamma
 * face_area (the supplement's adiabatic W of the isolated circular punch). */
PetscErrorCode SnapGeometryReportFace(SnapModel m, SnapSummary s);
/* Fp_theory<sfx>, d_max_theory<sfx>, W_theory<sfx> in the geometry's cell
 * (SnapGeometrySetCell) and Fp_isolated<sfx> (and d_max_isolated<sfx> where
 * finite) at contact modulus E [stress] and work of adhesion dgamma. */
PetscErrorCode SnapGeometryReportTheory(SnapGeometry geo, PetscReal E, PetscReal dgamma, const char *suffix, SnapSummary s);
