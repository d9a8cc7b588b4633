# One GoogleTest executable for the whole suite: every tests/**/*.cpp, with the styles linked in
# (an OBJECT library, so every registration is present) and the granula binary built first for
# the tests that run it as a child process.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB_RECURSE GRANULA_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(granula_tests ${GRANULA_TEST_SOURCES})
target_link_libraries(granula_tests PRIVATE granula_styles granula_core granula_vtk GTest::gtest_main ${VTK_LIBRARIES})
target_include_directories(granula_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(
  granula_tests PRIVATE GRANULA_BINARY="$<TARGET_FILE:granula>"
                        GRANULA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                        GRANULA_BINARY_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(granula_tests granula)
vtk_module_autoinit(TARGETS granula_tests MODULES ${VTK_LIBRARIES})

gtest_discover_tests(granula_tests DISCOVERY_TIMEOUT 60
                     WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# The Python tools of the study (tools/study, tools/analyze_campaign, tools/plot_sample): unit tests
# on synthetic data, and the pipeline campaign -> analysis -> figures on the tiny campaign.
add_test(NAME tools.study_analysis
         COMMAND /usr/bin/python3 -m unittest discover -v -s ${CMAKE_CURRENT_SOURCE_DIR}/tools
                 -p test_study_analysis.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME tools.campaign_pipeline
         COMMAND /usr/bin/python3 -m unittest discover -v -s ${CMAKE_CURRENT_SOURCE_DIR}/tools
                 -p test_campaign_pipeline.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME tools.tutorial
         COMMAND /usr/bin/python3 -m unittest discover -v -s ${CMAKE_CURRENT_SOURCE_DIR}/tools
                 -p test_tutorial.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(tools.study_analysis tools.campaign_pipeline tools.tutorial PROPERTIES
                     ENVIRONMENT "GRANULA_BINARY=$<TARGET_FILE:granula>;GRANULA_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
set_tests_properties(tools.campaign_pipeline tools.tutorial PROPERTIES TIMEOUT 600)
# doc/validation/protocol.md quotes the main job's states: they must be this build's.
add_test(NAME tools.doc_main_job
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/doc_main_job --check
                 --granula $<TARGET_FILE:granula>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(tools.doc_main_job PROPERTIES TIMEOUT 600)
