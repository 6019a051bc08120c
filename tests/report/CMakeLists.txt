# The writers' internals (src/report/internal): the page's text rules, its SVG plot and the tables
# of results.h5 (columns and units from the output descriptions). The files
# themselves are checked end to end by tests/campaign (report.html in Chromium, results.h5).
roughvib_gtest(report_tests h5_table_test.cpp html_text_test.cpp svg_plot_test.cpp warnings_test.cpp)
target_link_libraries(report_tests PRIVATE roughvib_report)

# Issue 17: analyze's outputs replaced as one set; its output folder never holds an input.
if(EXISTS /usr/bin/python3)
  add_test(NAME report.output_set_atomic
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/output_set_test.py $<TARGET_FILE:roughvib>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/output-set)
endif()

# Issue 27: accelerometer, velocity and displacement records: the quantity and its unit on every
# axis of report.html, in results.h5, summary.json and peaks.csv; a warning repeating per record
# grouped on the terminal and in the report.
if(EXISTS /usr/bin/python3)
  add_test(NAME report.quantity_units
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/quantity_units_test.py $<TARGET_FILE:roughvib>
                   ${CMAKE_CURRENT_BINARY_DIR}/quantity-units)
endif()

# Issue 34 items 7 and 9: control characters and bidi overrides in names escaped on the terminal
# and in report.html, CSV text cells guarded against formulas, a 5 MB campaign name bounded.
if(EXISTS /usr/bin/python3)
  add_test(NAME report.hostile_text
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/hostile_text_test.py $<TARGET_FILE:roughvib>
                   ${CMAKE_CURRENT_BINARY_DIR}/hostile-text)
endif()

# Issue 34: the five outputs are one commit (a signal before or after the switch, SIGKILL, 12
# concurrent pairs into one folder: never a mixed set, the message true); -o under a file,
# through a dangling symlink, on a read-only file system: exit 2 in roughvib's words; a symlinked
# default analysis folder refused unless -o names it.
if(EXISTS /usr/bin/python3)
  add_test(NAME report.output_commit
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/output_commit_test.py $<TARGET_FILE:roughvib>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/output-commit)
  set_tests_properties(report.output_commit PROPERTIES TIMEOUT 900)
endif()
