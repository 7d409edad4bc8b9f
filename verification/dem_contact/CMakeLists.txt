# Head-on normal contact against Boost.Odeint and restitution / duration against the damped
# oscillator (issue 4, points 1 and 2).
lbdem_add_case(NAME dem_contact SOURCES test_dem_contact.cpp LABELS fast TIMEOUT 300 LIBS Boost::headers)
