blinkspot_catch_test(NAME test_record SOURCES test_record.cpp LIBS blinkspot_cmodel)
blinkspot_catch_test(NAME test_top_params SOURCES test_top_params.cpp LIBS blinkspot_cmodel)
