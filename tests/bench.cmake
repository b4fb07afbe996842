# evoik-bench smoke tests: every experiment at its smallest size (seconds).
# Included by tests/CMakeLists.txt. No timing assertions.
if(EVOIK_BUILD_BENCH AND TARGET evoik-bench)
  set(_bench_smoke ${PROJECT_SOURCE_DIR}/bench/smoke_test.cmake)
  set(_bench_out ${CMAKE_CURRENT_BINARY_DIR}/bench-smoke)

  # name  "args separated by |"  extra -D definitions...
  function(evoik_bench_smoke name args)
    add_test(NAME ${name}
      COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:evoik-bench> "-DARGS=${args}" ${ARGN} -P ${_bench_smoke})
    set_tests_properties(${name} PROPERTIES TIMEOUT 120 SKIP_REGULAR_EXPRESSION "BENCH_SKIP" LABELS bench)
  endfunction()

  evoik_bench_smoke(bench.table2
    "table2|--targets|2|--seeds|1|--quiet|--json|--out|${_bench_out}/table2"
    -DOUT=${_bench_out}/table2 -DJSON=array "-DFILES=table2.csv|table2.json")
  evoik_bench_smoke(bench.table2_paper_only
    "table2|--targets|1|--seeds|1|--method|paper|--robots|scara|--no-tight|--quiet")
  evoik_bench_smoke(bench.rows
    "rows|--seeds|1|--quiet|--json|--out|${_bench_out}/rows"
    -DOUT=${_bench_out}/rows -DJSON=array "-DFILES=table2_rows.csv|table2_rows.json")
  evoik_bench_smoke(bench.figures
    "figures|--targets|1|--seeds|1|--noise-step|1|--max-generations|200|--quiet|--json|--out|${_bench_out}/figures"
    -DOUT=${_bench_out}/figures -DJSON=object "-DFILES=fig1.csv|fig2.csv|fig3.csv|fig1.gp|fig2.gp|fig3.gp|figures.json")
  evoik_bench_smoke(bench.peers
    "peers|--targets|1|--batch|4|--backend|threads|--kdl-max-iterations|50|--quiet|--json|--out|${_bench_out}/peers"
    -DOUT=${_bench_out}/peers -DJSON=object "-DFILES=peers.csv|peers.json|peers_trials.csv"
    "-DCONTAINS=peers_trials.csv|robot,tolerance,solver,method,problem_id,succeeded,time_us,generations")
  evoik_bench_smoke(bench.throughput
    "throughput|--robot|scara|--batch|16|--threads|2|--quiet|--json|--out|${_bench_out}/throughput"
    -DOUT=${_bench_out}/throughput -DJSON=object "-DFILES=throughput.csv|throughput.json")
  evoik_bench_smoke(bench.solutions
    "solutions|--robots|scara,ur5|--targets|3|--quiet|--json|--out|${_bench_out}/solutions"
    -DOUT=${_bench_out}/solutions -DJSON=object "-DFILES=solutions.csv|solutions.json"
    "-DCONTAINS=solutions.csv|robot,dof,targets,asked")
  evoik_bench_smoke(bench.stall
    "stall|--robots|scara|--targets|8|--stalls|5|--max-generations|50|--quiet|--json|--out|${_bench_out}/stall"
    -DOUT=${_bench_out}/stall -DJSON=object "-DFILES=stall.csv|stall.json"
    "-DCONTAINS=stall.csv|robot,dof,backend,stall_generations")
  evoik_bench_smoke(bench.orientation
    "orientation|--robots|scara,panda|--targets|3|--kdl-max-iterations|50|--quiet|--json|--out|${_bench_out}/orientation"
    -DOUT=${_bench_out}/orientation -DJSON=object "-DFILES=orientation.csv|orientation.json"
    "-DCONTAINS=orientation.csv|robot,dof,task,solver")
  evoik_bench_smoke(bench.reach
    "reach|--robots|scara|--cells|2|--directions|2|--caps|5,20|--quiet|--json|--out|${_bench_out}/reach"
    -DOUT=${_bench_out}/reach -DJSON=object "-DFILES=reach.csv|reach.json"
    "-DCONTAINS=reach.csv|robot,backend,orientation,voxel_mm")
  evoik_bench_smoke(bench.path
    "path|--robots|scara,ur5|--paths|2|--waypoints|4|--loops|1|--laps|2|--lap-waypoints|6|--kdl-max-iterations|50|--quiet|--json|--out|${_bench_out}/path"
    -DOUT=${_bench_out}/path -DJSON=object "-DFILES=path.csv|path.json"
    "-DCONTAINS=path.csv|robot,dof,solver,kind,tolerance,waypoints")
  evoik_bench_smoke(bench.budget
    "budget|--robots|scara|--targets|3|--budgets|50, 1000|--quiet|--json|--out|${_bench_out}/budget"
    -DOUT=${_bench_out}/budget -DJSON=object "-DFILES=budget.csv|budget.json"
    "-DCONTAINS=budget.csv|robot,tolerance,solver,budget_us")
  evoik_bench_smoke(bench.chains
    "chains|--sizes|2,7|--chains|2|--targets|2|--kdl-max-iterations|50|--quiet|--json|--out|${_bench_out}/chains"
    -DOUT=${_bench_out}/chains -DJSON=object "-DFILES=chains.csv|chains.json"
    "-DCONTAINS=chains.csv|dof,chains,prismatic_joints,tolerance,solver")
  evoik_bench_smoke(bench.chains_bad_size "chains|--sizes|33|--quiet" -DEXPECT_RC=2)
  evoik_bench_smoke(bench.chains_size_not_digits "chains|--sizes|1e1|--quiet" -DEXPECT_RC=2)
  evoik_bench_smoke(bench.budget_underflows "budget|--budgets|1e-400|--quiet" -DEXPECT_RC=2)
  evoik_bench_smoke(bench.report
    "report|--tiny|--no-opencl|--quiet|--out|${_bench_out}/report"
    -DOUT=${_bench_out}/report "-DFILES=report.md|table2.csv|fig1.csv|peers.csv|throughput.csv|solutions.csv"
    "-DCONTAINS=report.md|## Regenerate")
  # without gnuplot the report is still written, and says so
  evoik_bench_smoke(bench.report_without_gnuplot
    "report|--tiny|--no-opencl|--quiet|--out|${_bench_out}/report-nognuplot"
    -DOUT=${_bench_out}/report-nognuplot -DPATH_OVERRIDE=/nonexistent-evoik-bench-path
    "-DFILES=report.md|fig1.csv|fig1.gp" "-DCONTAINS=report.md|**No images:** gnuplot not found")
  evoik_bench_smoke(bench.bad_backend "table2|--backend|nope|--quiet" -DEXPECT_RC=2)
  evoik_bench_smoke(bench.bad_method "throughput|--method|fast|--quiet" -DEXPECT_RC=2)
  if(EVOIK_WITH_OPENCL)
    # skipped (exit 3) where no OpenCL platform/device is usable
    evoik_bench_smoke(bench.throughput_opencl
      "throughput|--robot|scara|--backend|both|--batch|8|--quiet|--json"
      -DJSON=object)
  endif()
endif()
