# common/recording: the recording file (SQLite, docs/recording.md): its writer and reader,
# the losses it accounts for, and the analyses every service and tool may run on it
# (match summary, localisation error, the diff of two recordings). No DDS entities: samples
# are stored and decoded as CDR (common/dds/cdr).
add_library(qs_recording STATIC
  sqlite.cpp
  log_format.cpp
  sample_block.cpp
  losses.cpp
  log_writer.cpp
  log_reader.cpp
  localisation_error.cpp
  log_diff.cpp
  match_summary.cpp
  decoded_tables.cpp
  mcap_writer.cpp
  log_export.cpp)
target_link_libraries(qs_recording PUBLIC qs_dds qs_util SQLite::SQLite3 PRIVATE PkgConfig::ZSTD)
target_compile_options(qs_recording PRIVATE ${QS_WARNINGS})

qs_install_dev(TARGETS qs_recording)  # installed (component dev)
