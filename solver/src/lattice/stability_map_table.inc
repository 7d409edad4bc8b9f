// tau, max Mach BGK, max Mach TRT — generated from reference-data/lbm_stability/stability_map.csv
{0.501, 0.0, 0.0}, {1.0, 0.0, 0.0},
