"""Named numerical tolerances, each with the reason for its value.

All generators are handled with unit-norm force parts, so the absolute tolerances below
compare quantities of order one.
"""

#: Largest deviation of R^T R from the identity (and of det R from 1) accepted for a contact
#: rotation. Rotations typed into configuration files with 6-7 digits are orthonormal to about
#: 1e-7; anything further off is a mistake, not rounding.
ROTATION_TOL = 1e-6

#: A normal vector shorter than this is treated as zero (it cannot be normalised reliably).
MIN_NORMAL_NORM = 1e-9

#: Two unit contact normals are parallel when |n1 - n2| (about the angle between them, in rad) is
#: below this: rounding of a normalised normal is about 1e-16, a real tilt of 1e-9 rad is nothing
#: a robot's surfaces can tell apart.
PARALLEL_NORMALS_TOL = 1e-9

#: The force generators positively span R^3 ("arbitrary CoM acceleration") when the convex hull
#: of the *unit* force generators contains the ball of this radius about the origin: every unit
#: force direction d has a generator u with d.u <= -FORCE_SPAN_TOL. The value sits well above the
#: rounding of a 3-D hull of unit vectors (about 1e-15) and well below any physical friction
#: margin (a 1e-6 change of mu moves the inradius by about 1e-6).
FORCE_SPAN_TOL = 1e-9

#: A central direction v is used for the paper's second case without the exact 3-D hull when
#: every unit force generator makes an angle of less than acos(0.2) (about 78 degrees) with it.
#: Below that the normalised 5-D points spread over a factor > 5 and a better-centred v from the
#: hull is worth its cost.
CENTRAL_DIRECTION_MIN_MARGIN = 0.2

#: Relative singular-value threshold for the rank of a generator matrix. Exactly degenerate
#: geometry (contacts on a line, parallel planes) gives singular values of 1e-16 relative;
#: genuine directions in a robot's contact set are above 1e-6 relative.
RANK_RTOL = 1e-10

#: A generator matrix is full rank without an SVD when the eigenvalues of its Gram matrix are
#: within this ratio (singular values within 1e-4): far from RANK_RTOL, so rounding in the Gram
#: matrix (about 1e-16 relative) cannot change the answer.
CLEAR_RANK_RTOL = 1e-8

#: Two unit WCM rows closer than this (Euclidean) are one facet. Qhull's triangulated pieces of a
#: facet carry the same hyperplane up to about 1e-13; distinct facets of the cones met here
#: differ by far more than 1e-8.
ROW_MERGE_TOL = 1e-8

#: The hull of a pointed cone is taken with a given central direction y only when every unit
#: generator has y . g >= this; below it the projected points spread over more than 100 times the
#: unit and the best-centred direction is worth its LP (about 2 ms). When even the best-centred
#: direction makes less than this (a cone pointed by a hair, or not pointed), the cone's facets are
#: taken from the hull of its unit generators with the origin instead (`mcwcm.cone`).
WELL_CENTRED_MARGIN = 1e-2

#: A facet of the hull of the origin and the unit generators of a cone is a facet of the cone when
#: the origin lies within this of it; the same bound decides that a cone is its whole span
#: (`mcwcm.linalg.positive_combination_depth`). Rounding puts the origin at most 2e-14 off the
#: facets it is on (measured: 34,000 such facets of the touching-duals family and of small random
#: sets, and those of 120 random sets of 8-24 contacts; the next offset seen was 7e-9, a genuine
#: cap). It is much
#: smaller than FORCE_SPAN_TOL on purpose: a cap facet taken for a cone facet makes a row that cuts
#: the generators by at most this, but cuts unit wrenches that need forces of 1 / depth by O(1),
#: so the band of cones that get such a row must be as thin as rounding allows.
ORIGIN_FACET_TOL = 1e-12

#: After Qhull retried with other options, a facet must hold every point and touch at least e of
#: them within this distance (points are unit-scale projections of unit generators): exact facets
#: meet their points to about 1e-15, a wide merge misses them by far more than 1e-9.
FACET_TIGHTNESS_TOL = 1e-9

#: Every generator must satisfy every computed row up to this (rows are unit, generators are
#: scaled to unit force part): the post-condition that catches a wrong facet before it is used.
GENERATOR_CHECK_TOL = 1e-7

#: A strictly positive dependency certifies that a cone is its whole span when the all-ones vector,
#: projected onto the null space of the unit generators, stays above this in every entry. The
#: entries start at 1 and move by O(1); rounding moves them by about 1e-15.
POSITIVE_DEPENDENCY_MIN = 1e-6

#: Support threshold of the max-support LP: a generator belongs to the lineality space when the
#: LP's t_j (which is 0 or 1 at the optimum) is below this.
LINEALITY_SUPPORT_THRESHOLD = 0.5

#: Residual (1-norm, relative to 1 + |w|) below which the ground-truth LP calls a wrench feasible.
#: HiGHS's primal feasibility tolerance is 1e-7 on scaled rows.
LP_FEASIBILITY_TOL = 1e-7
