# The writers' internals (src/report/internal): the page's text rules and its SVG plot. The files
# themselves are checked end to end by tests/campaign (report.html in Chromium, results.h5).
roughvib_gtest(report_tests html_text_test.cpp svg_plot_test.cpp)
target_link_libraries(report_tests PRIVATE roughvib_report)
