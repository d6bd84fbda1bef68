add_executable(tslc tslc.cpp)
target_link_libraries(tslc PRIVATE tessera_slc)

# tslc -o and --info end to end (metadata like sloinfo, specialised string parameters).
add_test(NAME tslc.info COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tslc_info_test.sh $<TARGET_FILE:tslc>)
