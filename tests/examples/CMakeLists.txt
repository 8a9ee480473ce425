# The out-of-tree plug-in example, built against a freshly installed package (plugin_example_test.sh).
add_test(NAME PluginExample.BuildsAgainstTheInstalledPackageAndRunsInABatch
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plugin_example_test.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/plugin_example)
set_tests_properties(PluginExample.BuildsAgainstTheInstalledPackageAndRunsInABatch
                     PROPERTIES LABELS unit TIMEOUT 600)
