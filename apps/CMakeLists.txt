add_executable(deferred_demo deferred_demo/main.cpp)
target_link_libraries(deferred_demo PRIVATE voltex)
