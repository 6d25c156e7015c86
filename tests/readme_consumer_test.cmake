# CTest script: the README's own library snippet, built against the
# installed package. Installs BUILD_DIR into a fresh PREFIX, writes every
# fenced block of README.md that follows a line
# "<!-- readme-consumer: FILE -->" into WORK_DIR/FILE (so the snippet and
# the test cannot drift apart), configures that project with
# CMAKE_PREFIX_PATH=PREFIX (find_package(axzb) and the target names the
# README gives), builds it, and runs what it built: calibrate_poses must
# succeed; calibrate_images, given no data set, must fail with the reader's
# one-line message; check_drift (the pose-level planning library) must
# succeed; and the link lines of calibrate_poses and check_drift must hold
# no OpenCV library.
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DCXX=... -P readme_consumer_test.cmake
cmake_minimum_required(VERSION 3.16)
set(prefix ${WORK_DIR}/prefix)
set(project ${WORK_DIR}/project)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${project})
# The libraries, headers and package files (not the Python component).
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} --component Unspecified
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed: ${err}")
endif()

file(READ ${SOURCE_DIR}/README.md readme)
set(marker "<!-- readme-consumer: ")
set(written "")
while(TRUE)
  string(FIND "${readme}" "${marker}" at)
  if(at EQUAL -1)
    break()
  endif()
  string(LENGTH "${marker}" marker_length)
  math(EXPR name_at "${at} + ${marker_length}")
  string(SUBSTRING "${readme}" ${name_at} -1 readme)
  string(FIND "${readme}" " -->" name_end)
  string(SUBSTRING "${readme}" 0 ${name_end} name)
  # The block: from the line after its opening fence to its closing fence.
  string(FIND "${readme}" "```" fence)
  string(SUBSTRING "${readme}" ${fence} -1 readme)
  string(FIND "${readme}" "\n" line_end)
  math(EXPR body_at "${line_end} + 1")
  string(SUBSTRING "${readme}" ${body_at} -1 readme)
  string(FIND "${readme}" "```" close)
  if(close EQUAL -1)
    message(FATAL_ERROR "README.md: the block of ${name} is not closed")
  endif()
  string(SUBSTRING "${readme}" 0 ${close} body)
  file(WRITE ${project}/${name} "${body}")
  list(APPEND written ${name})
  math(EXPR after "${close} + 3")
  string(SUBSTRING "${readme}" ${after} -1 readme)
endwhile()
foreach(required CMakeLists.txt calibrate_poses.cc calibrate_images.cc check_drift.cc)
  if(NOT required IN_LIST written)
    message(FATAL_ERROR "README.md has no block marked <!-- readme-consumer: ${required} --> (found: ${written})")
  endif()
endforeach()

execute_process(COMMAND ${CMAKE_COMMAND} -S ${project} -B ${project}/build -G "Unix Makefiles" -DCMAKE_BUILD_TYPE=Release
                        -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_PREFIX_PATH=${prefix}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the README's project does not configure against the installed package:\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${project}/build -j2
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the README's project does not build:\n${out}\n${err}")
endif()
execute_process(COMMAND ${project}/build/calibrate_poses
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR out STREQUAL "")
  message(FATAL_ERROR "calibrate_poses failed (${rc}): ${out} ${err}")
endif()
execute_process(COMMAND ${project}/build/calibrate_images ${WORK_DIR}/no_such_manifest.json
                RESULT_VARIABLE rc OUTPUT_VARIABLE image_out ERROR_VARIABLE image_err)
string(FIND "${image_err}" "no_such_manifest.json" named)
if(rc EQUAL 0 OR named EQUAL -1)
  message(FATAL_ERROR "calibrate_images on a missing manifest: exit ${rc}, \"${image_err}\"")
endif()
execute_process(COMMAND ${project}/build/check_drift RESULT_VARIABLE rc OUTPUT_VARIABLE drift_out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "check_drift failed (${rc}): ${drift_out} ${err}")
endif()
# Unix Makefiles (the default generator here) keep each link line in link.txt.
foreach(pose_level calibrate_poses check_drift)
  file(GLOB link_files ${project}/build/CMakeFiles/${pose_level}.dir/link.txt)
  if(NOT link_files)
    message(FATAL_ERROR "no link line of ${pose_level} under ${project}/build")
  endif()
  file(READ ${link_files} link_line)
  if(link_line MATCHES "opencv")
    message(FATAL_ERROR "${pose_level} links OpenCV: ${link_line}")
  endif()
endforeach()
message(STATUS "the README's snippet builds and runs against the installed package: ${out}${drift_out}")
