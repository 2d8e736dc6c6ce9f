# The `kaiten` command run as a user runs it.
function(kaiten_cli_test name exit stream match)
  if(NOT cli_timeout)
    set(cli_timeout 60)
  endif()
  add_test(NAME "cli: ${name}"
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:kaiten>;${ARGN}" -DEXIT=${exit}
                   -DSTREAM=${stream} "-DMATCH=${match}" -DTIMEOUT=${cli_timeout} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.cmake)
endfunction()

kaiten_cli_test("version" 0 stdout "^kaiten [0-9]+\\.[0-9]+\\.[0-9]+" --version)
kaiten_cli_test("help lists quat" 0 stdout "quat" --help)
kaiten_cli_test("quat show" 0 stdout "120° about" quat show axis:1,1,1:120)
# An option the command does not have: what does that here, or the nearest of its own (issue 22).
kaiten_cli_test("render --quick names --scale" 64 stderr "^kaiten: error: unknown option --quick for kaiten render: --scale 0.5 renders at half size \\(--quick is kaiten figures' preview\\) \\(see kaiten render --help\\)"
                render ${PROJECT_SOURCE_DIR}/scenes/examples/box.toml --quick)
kaiten_cli_test("a misspelt option names the nearest" 64 stderr "unknown option --sampels for kaiten render: did you mean --samples\\?"
                render ${PROJECT_SOURCE_DIR}/scenes/examples/box.toml --sampels 4)
kaiten_cli_test("figures --scale names --quick and --print" 64 stderr "unknown option --scale for kaiten figures: --quick \\(half size\\) or --print" figures --scale 2)
# A --set string the shell took the quotes off: how to quote it.
kaiten_cli_test("render --set a bare string says how to quote it" 1 stderr "--set material.blue.color=#4dabf7: .*; a string needs quotes that reach kaiten, so quote them for the shell too: --set 'material.blue.color=\"#4dabf7\"'"
                render ${PROJECT_SOURCE_DIR}/scenes/examples/shapes.toml --set material.blue.color=\#4dabf7 --still x.png)
kaiten_cli_test("render --set speaks kaiten's words before the TOML reader's" 1 stderr "^kaiten: error: --set canvas.background=transparent: transparent is no TOML value; a string needs quotes .* \\(the TOML reader: "
                render ${PROJECT_SOURCE_DIR}/scenes/examples/shapes.toml --set canvas.background=transparent --still x.png)
kaiten_cli_test("render --set of no TOML value" 1 stderr "^kaiten: error: --set canvas.size={x: VALUE is not one TOML value \\(the TOML reader: "
                render ${PROJECT_SOURCE_DIR}/scenes/examples/shapes.toml --set "canvas.size={x" --still x.png)
# --size that makes text small for the frame says so, and what --scale does instead.
kaiten_cli_test("render --size to 4K notes the text stays small" 0 stderr "^kaiten: note: --size 3840x2160 makes the canvas larger, not what is on it: .*16 px text is 0.7% of its height.*--scale 3"
                render ${PROJECT_SOURCE_DIR}/scenes/examples/box.toml --size 3840x2160 --still x.png --quiet)
kaiten_cli_test("quat show all conventions" 0 stdout "extrinsic-ZYZ" quat show z:30 --euler all)
kaiten_cli_test("quat rotate steps" 0 stdout "q p q⁻¹" quat rotate z:90 1,0,0 --steps)
kaiten_cli_test("quat compose" 0 stdout "q_tot = q3 q2 q1" quat compose x:90 y:90 z:90)
kaiten_cli_test("quat slerp json" 0 stdout "\"samples\"" quat slerp x:0 x:90 --samples 3 --json)
kaiten_cli_test("no verb" 64 stderr "^kaiten: error: kaiten needs a verb: quat, bench, diff, verify, sheet, render, figures, check-layout, help \\(see kaiten --help\\)")
kaiten_cli_test("unknown verb" 64 stderr "^kaiten: error: " frobnicate)
kaiten_cli_test("bad rotation" 64 stderr "^kaiten: error: rotation 'axis:0,0,0:90': the axis is zero" quat show axis:0,0,0:90)
kaiten_cli_test("nan angle" 64 stderr "not a finite number" quat rotate x:nan 1,0,0)
kaiten_cli_test("bad vector" 64 stderr "vector: expected 3 comma-separated numbers" quat rotate x:10 1,0)
kaiten_cli_test("bad convention" 64 stderr "Euler convention 'XYZ'" quat show z:1 --euler XYZ)
kaiten_cli_test("compose needs two" 64 stderr "^kaiten: error: " quat compose x:90)
kaiten_cli_test("bad samples" 64 stderr "^kaiten: error: .*samples" quat slerp x:0 x:90 --samples 1)
kaiten_cli_test("bad t" 64 stderr "^kaiten: error: " quat slerp x:0 x:90 --t abc)
# The algebra half and the calculator's rough edges (issue 11).
kaiten_cli_test("quat mul i j" 0 stdout "^i j\n  = k\n" quat mul i j)
kaiten_cli_test("quat mul written order" 0 stdout "= -60 \\+ 12i \\+ 30j \\+ 24k" quat mul 1,2,3,4 5,6,7,8)
kaiten_cli_test("quat table" 0 stdout "   j     j   -k   -1    i" quat table)
kaiten_cli_test("quat inv steps" 0 stdout "Fig. 7f: q⁻¹ = q̄ / \\|q\\|² = \\(0.0333333, <-0.0666667, -0.1, -0.133333>\\)" quat inv 1,2,3,4 --steps)
kaiten_cli_test("quat rotate chain" 0 stdout "first x:90, then y:90.*r'          \\(1, 0, 0\\)" quat rotate x:90 y:90 0,1,0)
kaiten_cli_test("quat slerp directions" 0 stdout "p = \\(0.707107, 0.707107, 0\\)" quat slerp 1,0,0 0,1,0 --t 0.5)
kaiten_cli_test("quat slerp ascending t" 0 stdout "t = 0   .*t = 0.1   .*t = 0.5   .*t = 1   " quat slerp x:0 x:90 --samples 3 --t 0.1)
kaiten_cli_test("quat route" 0 stdout "great circle  74.3893° of arc = 8272 km" quat route 35.68,139.69 37.77,-122.42)
kaiten_cli_test("quat unknown verb" 64 stderr "^kaiten: error: 'inverse' is not a verb of kaiten quat; did you mean 'inv'\\? The verbs: show, rotate" quat inverse 1,2,3,4)
kaiten_cli_test("quat misspelt verb" 64 stderr "'shw' is not a verb of kaiten quat; did you mean 'show'\\?.*\\(see kaiten quat --help\\)" quat shw x:90)
kaiten_cli_test("quat needs a verb" 64 stderr "^kaiten: error: kaiten quat needs a verb: show, rotate, compose, slerp, mul" quat)
kaiten_cli_test("unknown command" 64 stderr "'rendr' is not a verb of kaiten; did you mean 'render'\\?" rendr scene.toml)
kaiten_cli_test("errors point to the verb's help" 64 stderr "\\(see kaiten quat slerp --help\\)" quat slerp x:0)
kaiten_cli_test("slerp names the first bad token" 64 stderr "rotation 'x:abc'" quat slerp x:abc y:zz)
kaiten_cli_test("slerp direction and rotation" 64 stderr "'1,0,0' is a direction and 'x:9' a rotation" quat slerp 1,0,0 x:9)
kaiten_cli_test("quat operands with a dash" 0 stdout "^i -j\n  = -k\n" quat mul i -j)
kaiten_cli_test("quat operands with a dash and flags" 0 stdout "\"result\": \\[0, 1, -1, 1\\]" quat add i -j --json k)
kaiten_cli_test("quat negative exponent" 0 stdout "= 0.707107 \\+ 0.707107i" quat pow -i -0.5)
kaiten_cli_test("out of double's range" 64 stderr "'1e400' is out of the range of double precision \\(beyond ±1.8e308\\)" quat show x:1e400)
kaiten_cli_test("a long word is cut" 64 stderr "\\.\\.\\.' \\([0-9]+ characters\\) is not one" quat mul i aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa)

# kaiten diff: each exit code, idiff's spellings, the rule idiff 2.4 skips.
set(D ${CMAKE_CURRENT_SOURCE_DIR}/data/diff)
kaiten_cli_test("diff pass" 0 stdout "PASS" diff ${D}/base.png ${D}/same.png)
kaiten_cli_test("diff names its two thresholds" 0 stdout "pixels \\([0-9.]+%\\) over the warning threshold 1e-06 \\(--warn\\)\n  [0-9]+ pixels \\([0-9.]+%\\) over the failure threshold 1e-06 \\(--fail\\)\n" diff ${D}/base.png ${D}/same.png)
kaiten_cli_test("diff warn where idiff passes" 1 stdout "WARNING by warn threshold" diff -warn 0.005 -fail 0.05 ${D}/base.png ${D}/onepixel.png)
kaiten_cli_test("diff fail" 2 stdout "FAILURE" diff ${D}/base.png ${D}/offset.png)
kaiten_cli_test("diff failpercent allows" 0 stdout "PASS" diff --fail 0.001 --failpercent 100 --warnpercent 100 ${D}/base.png ${D}/offset.png)
kaiten_cli_test("diff hardfail" 2 stdout "FAILURE by hard fail" diff --fail 0.05 --warn 0.05 --hardfail 0.01 ${D}/base.png ${D}/onepixel.png)
kaiten_cli_test("diff sizes differ" 3 stdout "16x16x3 versus 20x16x3" diff ${D}/base.png ${D}/wide.png)
kaiten_cli_test("diff channels differ" 3 stdout "versus 16x16x4" diff ${D}/base.png ${D}/rgba.png)
kaiten_cli_test("diff unreadable" 4 stderr "notpng.png: cannot read image" diff ${D}/base.png ${D}/notpng.png)
kaiten_cli_test("diff truncated" 4 stderr "truncated.png: cannot read image" diff ${D}/base.png ${D}/truncated.png)
kaiten_cli_test("diff missing" 4 stderr "absent.png: no such file" diff ${D}/base.png ${D}/absent.png)
kaiten_cli_test("diff json" 2 stdout "\"verdict\": \"FAILURE\"" diff --json ${D}/base.png ${D}/offset.png)
kaiten_cli_test("diff bad threshold" 64 stderr "--fail must be a non-negative number" diff --fail -1 ${D}/base.png ${D}/same.png)
kaiten_cli_test("diff bad ignore" 64 stderr "--ignore '1,2,3': expected X,Y,WIDTH,HEIGHT" diff --ignore 1,2,3 ${D}/base.png ${D}/same.png)
kaiten_cli_test("diff ignore rectangle" 0 stdout "PASS" diff --fail 0.01 --warn 0.01 --ignore 3,4,1,1 ${D}/base.png ${D}/onepixel.png)

# kaiten verify on a copy of fixtures: fails, reports, updates, then passes.
add_test(NAME "cli: verify, report and update"
         COMMAND ${CMAKE_COMMAND} -DKAITEN=$<TARGET_FILE:kaiten> -DDATA=${D} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/verify-test
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/verify_test.cmake)

# kaiten bench and kaiten sheet as a user runs them.
set(M ${CMAKE_CURRENT_SOURCE_DIR}/data/mesh)
kaiten_cli_test("bench json keys" 0 stdout "\"render_ms_per_frame\".*\"encode_ms_per_frame\".*\"overlay_ms_per_frame\".*\"mtri_per_s\".*\"msamples_per_s\""
                bench --mesh ${M}/tetra.obj --size 96x64 --samples 4 --frames 2 --overlay)
kaiten_cli_test("bench stages" 0 stdout "stages on one thread, simd=[a-z0-9]+.*coverage and depth test +[0-9.]+ +[0-9.]+ %.*\"stages_ms_per_frame\".*\"resolve\""
                bench --frames 2 --size 320x240 --stages --no-encode)
kaiten_cli_test("bench targets" 0 stdout "^scalar (yes|active)\nsse2 (yes|active)" bench --targets)
kaiten_cli_test("bench missing mesh" 1 stderr "nope.obj: no such file" bench --mesh ${M}/nope.obj --frames 1)
kaiten_cli_test("bench bad size" 64 stderr "--size width: 0 is out of range" bench --mesh ${M}/tetra.obj --size 0x0)
kaiten_cli_test("bench absurd size" 64 stderr "100000x100000 exceeds" bench --mesh ${M}/tetra.obj --size 100000x100000)
kaiten_cli_test("bench bad samples" 64 stderr "samples 3" bench --mesh ${M}/tetra.obj --samples 3)
kaiten_cli_test("sheet labels" 0 stdout "wrote .*labels.png" sheet labels -o ${CMAKE_CURRENT_BINARY_DIR}/output/labels.png)
kaiten_cli_test("sheet unknown" 64 stderr "^kaiten: error: " sheet nonsense -o x.png)
kaiten_cli_test("diff unwritable heat map" 4 stderr "the folder /nonexistent-folder does not exist" diff --heatmap /nonexistent-folder/h.png ${D}/base.png ${D}/same.png)
kaiten_cli_test("bench output folder missing" 64 stderr "the folder /nonexistent-folder does not exist" bench --mesh ${M}/tetra.obj --output /nonexistent-folder/x.png)

# Case scripts (tests/cli/cases.sh): one ctest test a case, named "PREFIX: case".
function(kaiten_case_script prefix script arg)
  execute_process(COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/${script} --list OUTPUT_VARIABLE names
                  OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/${script}
                                                                  ${CMAKE_CURRENT_SOURCE_DIR}/cli/cases.sh)
  string(REPLACE "\n" ";" names "${names}")
  foreach(case IN LISTS names)
    add_test(NAME "${prefix}: ${case}"
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/${script} $<TARGET_FILE:kaiten> ${arg} ${CMAKE_CURRENT_BINARY_DIR}/${prefix} ${case})
    set_tests_properties("${prefix}: ${case}" PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)  # 77: skip in cases.sh
  endforeach()
endfunction()
# The hostile-input table; kaiten render (split and farm renders, --resume, stills, bad input; videos).
kaiten_case_script(hostile hostile.sh ${CMAKE_CURRENT_SOURCE_DIR}/data)
kaiten_case_script(render render.sh ${PROJECT_SOURCE_DIR})
kaiten_case_script(video video.sh ${PROJECT_SOURCE_DIR})  # kaiten render --video (skipped without ffmpeg)
kaiten_case_script(figures figures.sh ${PROJECT_SOURCE_DIR})  # kaiten figures and its gallery
kaiten_case_script(startup startup.sh ${PROJECT_SOURCE_DIR})  # no OpenImageIO until a format needs it
kaiten_case_script(faults faults.sh ${PROJECT_SOURCE_DIR})  # issue 21: killed, out of memory, locked, deleted mid-run
kaiten_case_script(watch watch.sh ${PROJECT_SOURCE_DIR})  # render --watch, and its page in headless Chromium
kaiten_case_script(slurm slurm.sh ${PROJECT_SOURCE_DIR})  # a one-node Slurm: the farm script as a 4-task array job
kaiten_case_script(report report.sh ${PROJECT_SOURCE_DIR})  # verify --report: its size and files, and the page in headless Chromium
kaiten_case_script(kit kit.sh ${PROJECT_SOURCE_DIR})  # verify: one-file tests, alternate goldens, --unused and --prune
kaiten_case_script(docs docs.sh ${PROJECT_SOURCE_DIR})  # every code block of README.md and docs/, run or checked
kaiten_case_script(schema schema.sh ${PROJECT_SOURCE_DIR})  # the scene schema, by Ajv and smol-toml (skipped without Node.js)
kaiten_case_script(gltf gltf.sh ${PROJECT_SOURCE_DIR})  # glTF animations against three.js (skipped without Node.js)
kaiten_case_script(print print.sh ${PROJECT_SOURCE_DIR})  # print sizes and the pHYs ImageMagick reads back
kaiten_case_script(alpha alpha.sh ${PROJECT_SOURCE_DIR})  # transparent frames, alpha video, a scene's print size
kaiten_case_script(shadows shadows.sh ${PROJECT_SOURCE_DIR})  # shadowed frames: the same bytes for any thread count and split
# The command reference is the program's own option tables (kaiten help), and so are the man pages.
add_test(NAME "cli: docs/reference/commands.md is kaiten help --markdown"
         COMMAND ${CMAKE_COMMAND} -DKAITEN=$<TARGET_FILE:kaiten> -DPAGE=${PROJECT_SOURCE_DIR}/docs/reference/commands.md -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/help_page.cmake)
kaiten_cli_test("help VERB is the verb's --help" 0 stdout "^Render a scene file to a PNG frame sequence.*--still TEXT" help render)
kaiten_cli_test("help VERB VERB" 0 stdout "^Print a rotation as quaternion" help quat show)
kaiten_cli_test("help names a verb it does not know" 64 stderr "^kaiten: error: kaiten help: 'rendr' is not a verb of kaiten \\(see kaiten --help\\)" help rendr)
kaiten_cli_test("help --markdown takes no verb" 64 stderr "kaiten help --markdown, --man and --schema document every verb: name none" help render --markdown)
kaiten_cli_test("help --man into a missing folder" 1 stderr "^kaiten: error: .*no-such-folder" help --man ${CMAKE_CURRENT_BINARY_DIR}/no-such-folder)

# The example scenes against their goldens, rendered in memory by kaiten verify --scenes
# (the goldens' tolerance policy for other machines: one step on 0.1% of the pixels).
kaiten_cli_test("verify example scenes" 0 stdout "verify: [1-9][0-9]* passed \\(0 with warnings\\), 0 failed, 0 missing golden, 0 written, 0 unreadable"
                verify --scenes ${PROJECT_SOURCE_DIR}/scenes/examples --golden ${CMAKE_CURRENT_SOURCE_DIR}/golden/scenes
                --fail 0.002 --failpercent 0.1 --hardfail 0.006)
# The tutorial's figures, in English and in Japanese, against their goldens.
foreach(lang en ja)
  kaiten_cli_test("verify tutorial figures (${lang})" 0 stdout "verify: [1-9][0-9]* passed \\(0 with warnings\\), 0 failed, 0 missing golden, 0 written, 0 unreadable"
                  verify --scenes ${PROJECT_SOURCE_DIR}/scenes/tutorial --golden ${CMAKE_CURRENT_SOURCE_DIR}/golden/tutorial/${lang} --lang ${lang}
                  --fail 0.002 --failpercent 0.1 --hardfail 0.006)
endforeach()
# Every frame of every tutorial and example scene, in both languages and at the three sizes
# kaiten figures makes (--quick, the default, --print): no text printed over text, none cut
# by its panel's edge (issue 19).
file(GLOB layout_scenes ${PROJECT_SOURCE_DIR}/scenes/tutorial/*.toml ${PROJECT_SOURCE_DIR}/scenes/examples/*.toml)
foreach(lang en ja)
  foreach(size quick default print)
    set(size_flag)
    if(NOT size STREQUAL "default")
      set(size_flag --${size})
    endif()
    set(cli_timeout 540)  # --print: about 60 s here
    kaiten_cli_test("layout of every frame (${lang}, ${size})" 0 stdout "frames and [0-9]+ composed stills of [0-9]+ scenes: no text overlaps or is cut"
                    check-layout ${layout_scenes} --lang ${lang} ${size_flag})
    unset(cli_timeout)
    set_tests_properties("cli: layout of every frame (${lang}, ${size})" PROPERTIES TIMEOUT 600)
  endforeach()
endforeach()
# The test scene of every key of a plot's given numbers (values placed round lines, ticks of
# several lines, legends of series and lines), at the default size and for print.
foreach(size default print)
  set(size_flag)
  if(size STREQUAL "print")
    set(size_flag --print)
  endif()
  kaiten_cli_test("layout of the plot of given numbers (${size})" 0 stdout "checked 5 frames of 1 scene: no text overlaps or is cut"
                  check-layout ${CMAKE_CURRENT_SOURCE_DIR}/data/plot/data-plot.toml ${size_flag})
endforeach()
kaiten_cli_test("check-layout finds text over text" 1 stdout "frame 0: panel 'p': \"second\" prints over \"first\" \\([0-9]+ px\\)"
                check-layout ${CMAKE_CURRENT_SOURCE_DIR}/data/layout/text-over-text.toml)
kaiten_cli_test("a takeaway's placeholders are checked where it is written" 1 stderr "bad-takeaway.toml:4:12: figure.takeaway: .*no object is named \"nobody\""
                check-layout ${CMAKE_CURRENT_SOURCE_DIR}/data/layout/bad-takeaway.toml)
kaiten_cli_test("check-layout finds text over a line it does not name" 1 stdout "frame 0: panel 'p': \"over the rule\" prints over the line 'rule' \\([0-9]+ px\\)"
                check-layout ${CMAKE_CURRENT_SOURCE_DIR}/data/layout/text-on-line.toml)
kaiten_cli_test("check-layout lets words lie on the line they name" 0 stdout "checked 1 frame of 1 scene: no text overlaps or is cut"
                check-layout ${CMAKE_CURRENT_SOURCE_DIR}/data/layout/text-on-own-line.toml)
kaiten_cli_test("a label names only overlays above it" 1 stderr "for-unknown.toml:8:7: overlay\\[0\\].for: no overlay above this one is named \"nothing\""
                check-layout ${CMAKE_CURRENT_SOURCE_DIR}/data/layout/for-unknown.toml)
kaiten_cli_test("check-layout --contrast finds a faint text" 1 stdout "frame 0: panel 'p': \"a light-grey note\" is too faint against what it is on \\(2\\.[0-9]:1, under 4\\.5:1\\)\nchecked 1 frame of 1 scene: 1 text problem\n"
                check-layout ${CMAKE_CURRENT_SOURCE_DIR}/data/layout/text-faint.toml --contrast)
kaiten_cli_test("check-layout judges contrast only when asked" 0 stdout "checked 1 frame of 1 scene: no text overlaps or is cut"
                check-layout ${CMAKE_CURRENT_SOURCE_DIR}/data/layout/text-faint.toml)
kaiten_cli_test("check-layout finds text cut by its panel" 1 stdout "panel 'p': \"a text far too long for its panel.*\" is cut by its edge"
                check-layout ${CMAKE_CURRENT_SOURCE_DIR}/data/layout/text-cut.toml)
kaiten_cli_test("verify scenes needs a folder" 64 stderr "--scenes .*tetra.obj is a regular file, not a folder of scene files"
                verify --scenes ${CMAKE_CURRENT_SOURCE_DIR}/data/mesh/tetra.obj --golden ${CMAKE_CURRENT_SOURCE_DIR}/golden/scenes)
