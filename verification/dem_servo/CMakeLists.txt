# Servo-controlled walls hold a target stress on a packing (issue 4, point 6).
lbdem_add_case(NAME dem_servo SOURCES test_dem_servo.cpp LABELS fast TIMEOUT 300)
