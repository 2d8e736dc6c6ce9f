# The `kaiten` command run as a user runs it.
function(kaiten_cli_test name exit stream match)
  add_test(NAME "cli: ${name}"
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:kaiten>;${ARGN}" -DEXIT=${exit}
                   -DSTREAM=${stream} "-DMATCH=${match}" -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.cmake)
endfunction()

kaiten_cli_test("version" 0 stdout "^kaiten [0-9]+\\.[0-9]+\\.[0-9]+" --version)
kaiten_cli_test("help lists quat" 0 stdout "quat" --help)
kaiten_cli_test("quat show" 0 stdout "120° about" quat show axis:1,1,1:120)
kaiten_cli_test("quat show all conventions" 0 stdout "extrinsic-ZYZ" quat show z:30 --euler all)
kaiten_cli_test("quat rotate steps" 0 stdout "q p q\\^-1" quat rotate z:90 1,0,0 --steps)
kaiten_cli_test("quat compose" 0 stdout "q_tot = q3 q2 q1" quat compose x:90 y:90 z:90)
kaiten_cli_test("quat slerp json" 0 stdout "\"samples\"" quat slerp x:0 x:90 --samples 3 --json)
kaiten_cli_test("no verb" 2 stderr "^kaiten: error: .*subcommand")
kaiten_cli_test("unknown verb" 2 stderr "^kaiten: error: " frobnicate)
kaiten_cli_test("bad rotation" 2 stderr "^kaiten: error: rotation 'axis:0,0,0:90': the axis is zero" quat show axis:0,0,0:90)
kaiten_cli_test("nan angle" 2 stderr "not a finite number" quat rotate x:nan 1,0,0)
kaiten_cli_test("bad vector" 2 stderr "vector: expected 3 comma-separated numbers" quat rotate x:10 1,0)
kaiten_cli_test("bad convention" 2 stderr "Euler convention 'XYZ'" quat show z:1 --euler XYZ)
kaiten_cli_test("compose needs two" 2 stderr "^kaiten: error: " quat compose x:90)
kaiten_cli_test("bad samples" 2 stderr "^kaiten: error: .*samples" quat slerp x:0 x:90 --samples 1)
kaiten_cli_test("bad t" 2 stderr "^kaiten: error: " quat slerp x:0 x:90 --t abc)
