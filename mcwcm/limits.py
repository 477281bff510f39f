"""The range of inputs mcwcm answers for, each limit with its reason.

Inside these limits every answer is right (checked against the LP on random and adversarial
configurations); outside them an input is refused with an error that names the field. They are
checked before anything is built, so that no input can make mcwcm allocate, loop or wait for
longer than it takes to say no.
"""

from __future__ import annotations

#: Largest |coordinate| of any position, point or CoM, in metres (world frame). Rows are computed
#: about the contacts' centroid and shifted from there; at 1e6 m the rounding of a moment arm is
#: 1e6 * 2.2e-16 = 2e-10 m, still far below any contact's size, while at 1e9 m it reaches
#: 0.2 um and a shifted row loses the digits that tell a force from its moment.
MAX_COORDINATE = 1e6

#: Largest length, width or vertex coordinate of a surface, in metres (the same reason).
MAX_LENGTH = 1e6

#: Friction coefficients outside [MIN_MU, MAX_MU] are refused. Below 1e-6 a pyramid's edges differ
#: from its normal by less than the 1e-10 relative rank tolerance allows to be resolved after
#: stacking with moments of order one; above 1e3 the normal is a 1e-3 component of every edge
#: and no surface on Earth has such friction (rubber on rough concrete is about 1).
MIN_MU = 1e-6
MAX_MU = 1e3

#: Largest number of pyramid sides. A 64-sided pyramid approximates the Coulomb cone to within
#: 1 - cos(pi / 64) = 0.12 % of mu, well below how well any friction coefficient is known (a few
#: per cent), while the 5-D hull's cost grows with every generator.
MAX_SIDES = 64

#: Largest number of corners of one polygon surface (a contact patch is a handful of corners).
MAX_VERTICES = 64

#: Largest number of point contacts in one set. Humanoid stances have at most 4 corners on each of
#: 4 end effectors; 128 leaves room for rich scenes while bounding the work below.
MAX_CONTACTS = 128

#: Largest total number of force generators (sum of sides) in one set. A 5-D hull has up to
#: O(N^2) facets: the worst set found at 512 generators (128 coplanar contacts on a circle, 4 sides
#: each) has 96,000 rows and takes 1.8 s on a 2-core Intel Xeon at 2.0 GHz; at 1024 it would be
#: about 7 s. 512 keeps every input well inside the 10 s any input must answer in.
MAX_GENERATORS = 512

#: Largest robot mass, kg. Humanoids weigh 30-150 kg; the limit keeps every wrench of a CoM
#: motion far from overflow whatever its lever arm.
MAX_MASS = 1e6

#: Largest configuration file, bytes. A file at the contact limit takes about 20 kB; 16 MiB
#: leaves room for comments and long descriptions and reads and parses in about a second.
MAX_FILE_BYTES = 16 * 1024 * 1024

#: Largest number of YAML/JSON values in a document once aliases are expanded, and its deepest
#: nesting. A configuration at the limits above has about 20,000 values and depth 5; aliases
#: that nest nine levels deep expand a 554-byte file to a billion values, which must be refused
#: before anything walks them.
MAX_DOCUMENT_VALUES = 1_000_000
MAX_DOCUMENT_DEPTH = 32


def describe() -> list[tuple[str, str]]:
    """The limits as (what, range) pairs, for the README and ``mcwcm analyze --help``."""
    return [
        ("coordinates (positions, points, CoM)", f"each within ±{MAX_COORDINATE:g} m"),
        ("surface lengths, widths, vertex coordinates", f"<= {MAX_LENGTH:g} m"),
        ("mu", f"{MIN_MU:g} to {MAX_MU:g}"),
        ("pyramid sides", f"3 to {MAX_SIDES}"),
        ("polygon vertices", f"3 to {MAX_VERTICES}"),
        ("contacts in one set", f"1 to {MAX_CONTACTS}"),
        ("force generators in one set (sum of sides)", f"<= {MAX_GENERATORS}"),
        ("mass", f"> 0 and <= {MAX_MASS:g} kg"),
        ("configuration file", f"<= {MAX_FILE_BYTES // (1024 * 1024)} MiB"),
        ("values in a file (aliases expanded), nesting", f"<= {MAX_DOCUMENT_VALUES:,}, depth <= {MAX_DOCUMENT_DEPTH}"),
    ]
