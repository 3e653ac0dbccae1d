# Bad input to the CAD path of remesh6d: every case must fail with exit status 2,
# print a one-line error naming the file or the option, and leave no output file
# (nor a temporary one) behind.
# Run by CTest with -DREMESH6D=... -DSOURCE_DIR=... -DWORK_DIR=...
cmake_minimum_required(VERSION 3.18)

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(good "${SOURCE_DIR}/cad_inputs/torus.brep")

file(WRITE "${WORK_DIR}/text.step" "this is plain text, not STEP\n")
file(WRITE "${WORK_DIR}/empty.step" "")
# A syntactically valid STEP file that holds no shape at all.
file(WRITE "${WORK_DIR}/header_only.step"
  "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION((''),'2;1');\n"
  "FILE_NAME('','',(''),(''),'','','');\nFILE_SCHEMA(('AUTOMOTIVE_DESIGN'));\n"
  "ENDSEC;\nDATA;\nENDSEC;\nEND-ISO-10303-21;\n")
file(WRITE "${WORK_DIR}/no_surface.geo"
  "SetFactory(\"OpenCASCADE\");\nPoint(1) = {0, 0, 0};\nPoint(2) = {1, 0, 0};\nLine(1) = {1, 2};\n")

set(failures 0)
# expect_failure(<name> <word the message must contain> <args...>)
function(expect_failure name word)
  set(out "${WORK_DIR}/${name}.msh")
  execute_process(COMMAND "${REMESH6D}" -o "${out}" ${ARGN}
    RESULT_VARIABLE rc OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr TIMEOUT 120)
  string(STRIP "${stderr}" message)
  set(problems "")
  if(NOT rc STREQUAL "2")
    list(APPEND problems "exit status '${rc}' (expected 2)")
  endif()
  if(message STREQUAL "")
    list(APPEND problems "no error message on stderr")
  endif()
  # One line: the last line of stderr is the error; nothing else was printed.
  string(FIND "${message}" "\n" newline)
  if(NOT newline EQUAL -1)
    list(APPEND problems "the error is not one line")
  endif()
  string(FIND "${message}" "${word}" found)
  if(found EQUAL -1)
    list(APPEND problems "the message does not name '${word}'")
  endif()
  if(EXISTS "${out}")
    list(APPEND problems "output file left behind")
  endif()
  file(GLOB partial "${WORK_DIR}/.*part*")
  if(partial)
    list(APPEND problems "temporary file left behind: ${partial}")
    file(REMOVE ${partial})
  endif()
  if(problems)
    message(SEND_ERROR "${name}: ${problems}\n  stderr: ${stderr}")
    math(EXPR failures "${failures} + 1")
    set(failures ${failures} PARENT_SCOPE)
  else()
    message(STATUS "${name}: ok (${message})")
  endif()
endfunction()

expect_failure(missing "${WORK_DIR}/missing.step" "${WORK_DIR}/missing.step")
expect_failure(text_step "${WORK_DIR}/text.step" "${WORK_DIR}/text.step")
expect_failure(empty_step "${WORK_DIR}/empty.step" "${WORK_DIR}/empty.step")
expect_failure(header_only_step "${WORK_DIR}/header_only.step" "${WORK_DIR}/header_only.step")
expect_failure(no_surface "${WORK_DIR}/no_surface.geo" "${WORK_DIR}/no_surface.geo")
expect_failure(size_zero "--size" "${good}" --size 0)
expect_failure(negative_anisotropy "--anisotropy" "${good}" --anisotropy -1)
expect_failure(unknown_option "--frobnicate" "${good}" --frobnicate)
# The output folder does not exist: fail before any work, naming the output
# (this -o comes after the default one, so it wins).
expect_failure(missing_folder "${WORK_DIR}/nowhere" "${good}" -o "${WORK_DIR}/nowhere/out.msh")
# The report's folder does not exist: fail before any work, and write no mesh.
expect_failure(missing_report_folder "${WORK_DIR}/nowhere" "${good}" --report
  "${WORK_DIR}/nowhere/report.json")
expect_failure(analytic_missing_report_folder "${WORK_DIR}/nowhere" --surface f2 --report
  "${WORK_DIR}/nowhere/report.json")

if(failures GREATER 0)
  message(FATAL_ERROR "${failures} bad-input case(s) misbehaved")
endif()
