# `roughvib analyze`: the campaign manifest, the per-record analysis with its cache, the
# frequency series and their fit, the closed-form and simulator predictions, the model of
# the outputs (every result struct described once); `roughvib synth`.
find_package(ZLIB REQUIRED)   # content keys of the cache (CRC-32 + Adler-32)
add_library(roughvib_campaign
  manifest.cpp
  results.cpp
  record.cpp
  cache.cpp
  series.cpp
  lines.cpp
  checks.cpp
  predictions.cpp
  analysis.cpp
  outputs.cpp
  warnings.cpp
  synth.cpp
)
target_include_directories(roughvib_campaign PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(roughvib_campaign PUBLIC roughvib_study roughvib_fit roughvib_sim roughvib_signal roughvib_io
                      PRIVATE ZLIB::ZLIB)
roughvib_unity(roughvib_campaign 4)  # top-level CMakeLists.txt says why
