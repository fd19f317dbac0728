find_package(CLI11 2 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# kickdyn_add_example(<name> <sources...> [LIBS <libs...>])
function(kickdyn_add_example name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE kickdyn::kickdyn kickdyn_warnings CLI11::CLI11 nlohmann_json::nlohmann_json
    ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endfunction()

# kickdyn_add_cli_test(<name> <regex or ""> <command...>): runs an example in ctest; passes on exit 0 and, when given,
# output matching the regex.
function(kickdyn_add_cli_test name regex)
  add_test(NAME ${name} COMMAND ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS "cli")
  if(regex)
    set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION "${regex}")
  endif()
endfunction()

# --- kick_trajectory (foundation issue) ---
kickdyn_add_example(kick_trajectory kick_trajectory.cpp)
kickdyn_add_cli_test(cli_kick_trajectory_ok "\"status\":\"ok\"" kick_trajectory --ball 0.15,-0.1 --direction 0 --samples 10)
kickdyn_add_cli_test(cli_kick_trajectory_reduced "\"speed\":([01]\\.|2\\.[0-4])" kick_trajectory --ball 0.15,-0.1 --direction -10 --speed 2.5 --foot right)
kickdyn_add_cli_test(cli_kick_trajectory_refused "\"status\":\"non_positive_speed\".*exit=2"
  sh -c "$<TARGET_FILE:kick_trajectory> --ball 0.15,-0.1 --direction 0 --speed -1 || echo exit=$?")
kickdyn_add_cli_test(cli_kick_trajectory_bad_ball "\"status\":\"invalid_input\".*exit=2"
  sh -c "$<TARGET_FILE:kick_trajectory> --ball 0.15 --direction 0 || echo exit=$?")
# --- zmp_eval (balance estimation) ---
if(KICKDYN_HAS_URDF)
  kickdyn_add_example(zmp_eval zmp_eval.cpp LIBS kickdyn::urdf)
  target_compile_definitions(zmp_eval PRIVATE KICKDYN_ZMP_EVAL_HAS_URDF)
else()
  kickdyn_add_example(zmp_eval zmp_eval.cpp)
endif()
set(KICKDYN_ZMP_EVAL_DATA ${PROJECT_SOURCE_DIR}/tests/data)
kickdyn_add_cli_test(cli_zmp_eval_nao
  "^id,note,fx,fy,fz,tx,ty,tz,zmp_x,zmp_y,status,dzmpx_dtheta_HeadYaw,.*\n0,zero,.*,ok,.*\n1,moving,.*,ok,.*\n2,thrown,.*,nan,nan,no_ground_contact,nan,"
  zmp_eval --model nao-v5 --root l_sole --states ${KICKDYN_ZMP_EVAL_DATA}/zmp_eval_nao_states.csv)
kickdyn_add_cli_test(cli_zmp_eval_independent_mimics "dzmpx_dtheta_RHipYawPitch,dzmpy_dtheta_RHipYawPitch,"
  zmp_eval --model nao-v6 --root r_sole --independent-mimics --states ${KICKDYN_ZMP_EVAL_DATA}/zmp_eval_nao_states.csv)
kickdyn_add_cli_test(cli_zmp_eval_bad_row "line 3: column 'dq_HeadPitch' is not a finite number: 'abc'.*exit=2"
  sh -c "$<TARGET_FILE:zmp_eval> --model nao-v5 --root l_sole --states ${KICKDYN_ZMP_EVAL_DATA}/zmp_eval_bad_row.csv 2>&1 || echo exit=$?")
kickdyn_add_cli_test(cli_zmp_eval_bad_root "root link 'no_link'.*exit=2"
  sh -c "$<TARGET_FILE:zmp_eval> --model nao-v5 --root no_link --states ${KICKDYN_ZMP_EVAL_DATA}/zmp_eval_nao_states.csv 2>&1 || echo exit=$?")
kickdyn_add_cli_test(cli_zmp_eval_missing_file "cannot open states file.*exit=2"
  sh -c "$<TARGET_FILE:zmp_eval> --model nao-v5 --root l_sole --states no_such.csv 2>&1 || echo exit=$?")
kickdyn_add_cli_test(cli_zmp_eval_no_model "exit=2"
  sh -c "$<TARGET_FILE:zmp_eval> --root l_sole --states ${KICKDYN_ZMP_EVAL_DATA}/zmp_eval_nao_states.csv 2>&1 || echo exit=$?")
kickdyn_add_cli_test(cli_zmp_eval_bad_urdf "zmp_eval: .*exit=2"
  sh -c "$<TARGET_FILE:zmp_eval> --urdf no_such.urdf --root l_sole --states ${KICKDYN_ZMP_EVAL_DATA}/zmp_eval_nao_states.csv 2>&1 || echo exit=$?")
# --- preview_control (balance control) ---
kickdyn_add_example(preview_control preview_control.cpp LIBS kickdyn_precompiled_control)
kickdyn_add_cli_test(cli_preview_control_run
  "^t,ref_x,ref_y,zmp_x,zmp_y,com_x,com_y,com_vx,com_vy,com_ax,com_ay,jerk_x,jerk_y\n0,0,0,0,0,0,0,0,0,0,0,[-0-9.e]+,[-0-9.e]+\n0.01,"
  preview_control --dt 0.01 --zc 0.2 --preview 0.5)
kickdyn_add_cli_test(cli_preview_control_gains
  "^{\"Gi\": [0-9.e+-]+, \"Gx\": \\[[0-9.e+-]+, [0-9.e+-]+, [0-9.e+-]+\\], \"Gp\": \\[-[0-9.e+-]+, [-0-9.e+, ]+\\]}\n$"
  preview_control --dt 0.005 --zc 0.814 --r 1e-6 --steps 4 --gains)
kickdyn_add_cli_test(cli_preview_control_reference "\n0.02,0,0.01,"
  sh -c "printf 't,zmp_x,zmp_y\\n0,0,0\\n0.01,0,0.01\\n0.02,0,0.01\\n' > preview_control_reference.csv && $<TARGET_FILE:preview_control> --dt 0.01 --zc 0.2 --steps 20 --reference preview_control_reference.csv")
kickdyn_add_cli_test(cli_preview_control_bad_dt "dt = 0 must be finite and positive.*exit=2"
  sh -c "$<TARGET_FILE:preview_control> --dt 0 --zc 0.2 --steps 10 2>&1 || echo exit=$?")
kickdyn_add_cli_test(cli_preview_control_bad_r "r = nan must be finite and positive.*exit=2"
  sh -c "$<TARGET_FILE:preview_control> --dt 0.01 --zc 0.2 --r nan --steps 10 2>&1 || echo exit=$?")
kickdyn_add_cli_test(cli_preview_control_no_preview "exactly one of --preview S and --steps N.*exit=2"
  sh -c "$<TARGET_FILE:preview_control> --dt 0.01 --zc 0.2 2>&1 || echo exit=$?")
kickdyn_add_cli_test(cli_preview_control_bad_reference "cannot open reference file.*exit=2"
  sh -c "$<TARGET_FILE:preview_control> --dt 0.01 --zc 0.2 --steps 10 --reference no_such.csv 2>&1 || echo exit=$?")
# --- nao_kick (engine issue) ---
kickdyn_add_example(nao_kick nao_kick.cpp LIBS kickdyn_precompiled_engine)
# The default kick completes with either balancer and either foot; the JSON line has every key of the issue.
# The keys come out sorted (nlohmann::json); start()'s timing keys (joint_rates_within_limits, kick_duration_s,
# planned_speed_mps, requested_speed_mps) fall between the issue's.
set(nao_kick_json "{\"aborted\":false,\"balancer\":\"(preview|lqr)\",\"ball_contact_speed\":[0-9.e+-]+,\"cycles\":[0-9]+,\"duration_s\":[0-9.e+-]+,\"joint_rates_within_limits\":true,\"kick_duration_s\":[0-9.e+-]+,\"max_zmp_error_m\":[0-9.e+-]+,\"min_support_margin_m\":[0-9.e+-]+,\"planned_speed_mps\":[0-9.e+-]+,\"requested_speed_mps\":[0-9.e+-]+,\"status\":\"ok\"}\n")
kickdyn_add_cli_test(cli_nao_kick_default "${nao_kick_json}csv-ok"
  sh -c "$<TARGET_FILE:nao_kick> --out nao_kick_default && test -s nao_kick_default/nao_kick.csv && echo csv-ok")
kickdyn_add_cli_test(cli_nao_kick_lqr_left "${nao_kick_json}"
  sh -c "$<TARGET_FILE:nao_kick> --balancer lqr --foot left --direction 15 --out nao_kick_lqr_left")
kickdyn_add_cli_test(cli_nao_kick_bad_option "exit=2"
  sh -c "$<TARGET_FILE:nao_kick> --balancer pid 2>&1 || echo exit=$?")
kickdyn_add_cli_test(cli_nao_kick_bad_ball "--ball must be X,Y.*exit=2"
  sh -c "$<TARGET_FILE:nao_kick> --ball 0.15 2>&1 || echo exit=$?")
# A ball the kick leg cannot reach is refused with a status and exit 2.
kickdyn_add_cli_test(cli_nao_kick_out_of_reach "\"status\":\"(ball_out_of_reach|unreachable|direction_into_support_leg)\".*exit=2"
  sh -c "$<TARGET_FILE:nao_kick> --ball 0.4,-0.1 2>/dev/null || echo exit=$?")
# --foot-contour: B-Human's 2013 contour lies 4–6 mm ahead of the sole outline's front (the default), so a 50° ball
# 5 mm further forward is reached with it and not with the default.
kickdyn_add_cli_test(cli_nao_kick_contour_2013 "${nao_kick_json}"
  sh -c "$<TARGET_FILE:nao_kick> --direction 50 --ball 0.215,-0.06 --foot-contour bhuman2013 --out nao_kick_contour_2013")
kickdyn_add_cli_test(cli_nao_kick_contour_default_refuses "\"status\":\"unreachable\".*exit=2"
  sh -c "$<TARGET_FILE:nao_kick> --direction 50 --ball 0.215,-0.06 2>/dev/null || echo exit=$?")
kickdyn_add_cli_test(cli_nao_kick_bad_contour "exit=2"
  sh -c "$<TARGET_FILE:nao_kick> --foot-contour round 2>&1 || echo exit=$?")
# A ball on a resting foot is refused with its clearance and exit 2.
kickdyn_add_cli_test(cli_nao_kick_ball_on_foot "\"message\":\"the ball's disc overlaps a resting foot's sole by [0-9.]+ mm.*\"status\":\"ball_overlaps_foot\".*exit=2"
  sh -c "$<TARGET_FILE:nao_kick> --ball 0.12,-0.09 2>/dev/null || echo exit=$?")
# --- nao_kick_sim (simulation issue): the closed loop in MuJoCo ---
if(KICKDYN_HAS_SIM)
  kickdyn_add_example(nao_kick_sim nao_kick_sim.cpp LIBS kickdyn::sim kickdyn_precompiled_engine)
  # --png renders through EGL (Mesa's software renderer needs no display); without EGL the option only says so.
  find_package(OpenGL QUIET COMPONENTS EGL)
  if(OpenGL_EGL_FOUND)
    target_link_libraries(nao_kick_sim PRIVATE OpenGL::EGL)
    target_compile_definitions(nao_kick_sim PRIVATE KICKDYN_NAO_KICK_SIM_RENDER)
  endif()
  set(nao_kick_sim_json "^{\"status\":\"[a-z_]+\",\"fell\":(true|false),\"max_tilt_deg\":[0-9.e+-]+,\"min_cop_margin_m\":[0-9.e+-]+,\"zmp_vs_cop_rms_m\":[0-9.e+-]+,\"ball_distance_m\":[0-9.e+-]+,\"ball_direction_deg\":[0-9.e+-]+,\"ball_speed_mps\":[0-9.e+-]+,")
  kickdyn_add_cli_test(cli_nao_kick_sim_default "${nao_kick_sim_json}.*csv-ok"
    sh -c "$<TARGET_FILE:nao_kick_sim> --out nao_kick_sim_default && test -s nao_kick_sim_default/nao_kick_sim.csv && echo csv-ok")
  kickdyn_add_cli_test(cli_nao_kick_sim_bad_option "exit=2"
    sh -c "$<TARGET_FILE:nao_kick_sim> --balancer pid 2>&1 || echo exit=$?")
  kickdyn_add_cli_test(cli_nao_kick_sim_bad_friction "\"status\":\"invalid_input\".*exit=2"
    sh -c "$<TARGET_FILE:nao_kick_sim> --friction 0 2>/dev/null || echo exit=$?")
  kickdyn_add_cli_test(cli_nao_kick_sim_bad_ball_solref "\"status\":\"invalid_input\".*exit=2"
    sh -c "$<TARGET_FILE:nao_kick_sim> --ball-solref 0.001,1 2>/dev/null || echo exit=$?")
  set_tests_properties(cli_nao_kick_sim_default cli_nao_kick_sim_bad_option cli_nao_kick_sim_bad_friction
                       cli_nao_kick_sim_bad_ball_solref
    PROPERTIES LABELS "cli;sim")
  if(OpenGL_EGL_FOUND)
    kickdyn_add_cli_test(cli_nao_kick_sim_png "png-ok"
      sh -c "$<TARGET_FILE:nao_kick_sim> --png --out nao_kick_sim_png > /dev/null && head -c 8 nao_kick_sim_png/ball_contact.png | od -c | grep -q 'P   N   G' && echo png-ok")
    set_tests_properties(cli_nao_kick_sim_png PROPERTIES LABELS "cli;sim")
  endif()
endif()
