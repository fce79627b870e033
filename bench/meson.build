swarmtrack_bench = executable('swarmtrack-bench', 'element_cost.cpp',
  dependencies : [eval_dep, scene_dep, gstapp_dep])
benchmark_dep = dependency('benchmark', required : get_option('benchmarks'))
if benchmark_dep.found()
  executable('swarmtrack-micro', 'micro.cpp', dependencies : [core_dep, scene_dep, benchmark_dep])
endif
