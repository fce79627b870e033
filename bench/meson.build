# swarmtrack-bench drives the elements through the evaluation's runner.
if is_variable('eval_dep')
swarmtrack_bench = executable('swarmtrack-bench', 'element_cost.cpp',
  dependencies : [eval_dep, scene_dep, gstapp_dep])
elif get_option('benchmarks').enabled()
  error('benchmarks=enabled needs tools (swarmtrack-bench uses the evaluation library)')
endif
benchmark_dep = dependency('benchmark', required : get_option('benchmarks'))
if benchmark_dep.found()
  executable('swarmtrack-micro', 'micro.cpp', dependencies : [core_dep, scene_dep, benchmark_dep])
endif
