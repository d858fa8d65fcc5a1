# cmake -DCLI=fieldcal-cli -DSAMPLES=resources/samples -DWORK=tmpdir -DSITE=ac -DMIN_FACTOR=4 -P bundled_correction.cmake
# Fits SAMPLES/SITE/snapshot.csv with the recommended defaults, evaluates on its tracks
# and requires the largest straight-line deviation to shrink by at least MIN_FACTOR.
file(MAKE_DIRECTORY "${WORK}")
execute_process(COMMAND "${CLI}" fit "${SAMPLES}/${SITE}/snapshot.csv" -o "${WORK}/${SITE}.json"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fit failed (${rc}): ${err}")
endif()
execute_process(COMMAND "${CLI}" evaluate "${WORK}/${SITE}.json" "${SAMPLES}/${SITE}/tracks.csv" --json
                RESULT_VARIABLE rc OUTPUT_VARIABLE json ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "evaluate failed (${rc}): ${err}")
endif()
string(JSON before GET "${json}" overall before max)
string(JSON after GET "${json}" overall after max)
message(STATUS "${SITE}: largest straight-line deviation ${before} -> ${after}")
# CMake's math() is integer-only: compare in units of 1e-4 (the values are plain decimals
# of a few cm).
function(to_ten_thousandths value out)
  if(NOT value MATCHES "^([0-9]+)(\\.([0-9]*))?$")
    message(FATAL_ERROR "not a plain decimal: ${value}")
  endif()
  set(int "${CMAKE_MATCH_1}")
  string(SUBSTRING "${CMAKE_MATCH_3}0000" 0 4 frac)
  math(EXPR v "${int} * 10000 + 1${frac} - 10000")
  set(${out} ${v} PARENT_SCOPE)
endfunction()
to_ten_thousandths("${before}" b)
to_ten_thousandths("${after}" a)
math(EXPR needed "${a} * ${MIN_FACTOR}")
if(b LESS needed)
  message(FATAL_ERROR "${SITE}: correction factor below ${MIN_FACTOR}x (${before} -> ${after})")
endif()
