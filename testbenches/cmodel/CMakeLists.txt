blinkspot_catch_test(NAME test_record SOURCES test_record.cpp LIBS blinkspot_cmodel)
