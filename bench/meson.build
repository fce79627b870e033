executable('ragdoll-threads', 'ragdoll_threads.cpp', dependencies : [core_dep, scene_dep])
