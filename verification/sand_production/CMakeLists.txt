# Sand production (issue 10, items 1, 2, 5): the coarse scene prepares statically (PFC criteria,
# consolidation of the intact sample, bonds, excavation of the cavity, flow spin-up with the
# grains held) and loads to a small strain; the preparation, the Mach number, the fluid mass and
# the produced-grain and break monitors are checked (fast). The study (slow, items 3-4 and the
# findings 1-6): study.py runs the paper's seven runs at the coarse resolution at δt/32 with MRT
# and force averaging, and again for three jittered seeds (ci/ensemble.py), draws Figs. 10-13 and
# evaluates the findings (test_study.cpp reports them; plot.py puts the figures in the report).
set(sand_sources test_sand_production.cpp test_study.cpp)
lbdem_add_case(NAME sand_production SOURCES ${sand_sources} LABELS fast TIMEOUT 120
               TARGET verify_sand_production FILTER "SandProduction.*")
lbdem_add_case(NAME sand_production_study SOURCES ${sand_sources} LABELS slow TIMEOUT 7200
               TARGET verify_sand_production FILTER "SandStudy.Coarse*")
# The medium and the paper's resolution (issue 10 item 5), the three strengths at 2.86 Pa/m, and
# compare.py's table of the three resolutions against findings 1-4 (after the coarse study).
lbdem_add_case(NAME sand_production_resolutions SOURCES ${sand_sources} LABELS slow TIMEOUT 14400
               TARGET verify_sand_production FILTER "SandStudy.MediumAndFull*")
set_tests_properties(sand_production_resolutions PROPERTIES DEPENDS sand_production_study)
