# The viewer under Xvfb (xvfb-run + xdotool, lavapipe, validation on): run_xvfb_test.sh.
add_executable(viewer_check check_screenshot.cpp)
target_link_libraries(viewer_check PRIVATE voltex_scene)
add_test(NAME viewer_xvfb
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_xvfb_test.sh $<TARGET_FILE:deferred_demo>
                 $<TARGET_FILE:viewer_check> ${CMAKE_CURRENT_SOURCE_DIR}/flight.script
                 ${CMAKE_BINARY_DIR}/test-output/viewer)
set_tests_properties(viewer_xvfb PROPERTIES TIMEOUT 120)
add_test(NAME viewer_xvfb_features
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_features_test.sh $<TARGET_FILE:deferred_demo>
                 $<TARGET_FILE:viewer_check> ${CMAKE_CURRENT_SOURCE_DIR}/features.script
                 ${CMAKE_BINARY_DIR}/test-output/viewer_features)
set_tests_properties(viewer_xvfb_features PROPERTIES TIMEOUT 120)
add_test(NAME viewer_xvfb_pcf_panel
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_pcf_panel_test.sh $<TARGET_FILE:deferred_demo>
                 $<TARGET_FILE:viewer_check> ${CMAKE_CURRENT_SOURCE_DIR}/pcf_panel.script
                 ${CMAKE_BINARY_DIR}/test-output/viewer_pcf_panel)
set_tests_properties(viewer_xvfb_pcf_panel PROPERTIES TIMEOUT 120)
