"""Analysis of a Granula study campaign (Szarf, Combe & Villard, "Polygons vs. clumps of discs").

readers      LAMMPS `fix ave/time` files (scalar and mode-vector) and the sample folders
observables  the per-sample quantities of the paper (xi, z*, phi_p, phi_t, psi, omega*, lambda,
             P(theta), S2, contact classes), each a documented function
tables       samples.csv, groups.csv, groups.md
figures      the figures of the study, PNG + SVG
"""
