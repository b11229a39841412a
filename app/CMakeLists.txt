add_executable(sgfusion
    main.cpp
    info_command.cpp
    snapshot_command.cpp
    source_options.cpp)
target_include_directories(sgfusion PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sgfusion PRIVATE sgf_core sgf_io sgf_render sgf_ui CLI11::CLI11 fmt::fmt
    nlohmann_json::nlohmann_json)
sgf_warnings(sgfusion)
