// Generated from reference-data/lbm_stability/stability_map.csv (tau, max Mach BGK, TRT, MRT);
// regenerate after re-measuring (ctest -L slow -R lbm_stability_map writes
// <results>/lbm_stability/stability_map_measured.csv). LbmStability.CompiledTableEqualsCsv keeps them equal.
{0.501, 0.0106614, 0.0179973, 0.0405873},
{0.502, 0.0215089, 0.033961, 0.0662625},
{0.505, 0.0548302, 0.0846656, 0.151109},
{0.51, 0.114376, 0.172722, 0.304854},
{0.52, 0.241263, 0.344597, 0.520381},
{0.55, 0.594811, 0.918473, 1.2},
{0.6, 1.18671, 1.1477, 1.2},
{0.7, 1.2, 1.2, 1.2},
{0.8, 1.2, 1.2, 1.2},
{0.9, 1.2, 1.2, 1.2},
{1, 1.2, 1.2, 1.2},
