# vk: compute core; state/geom/render: graphics state, primitives, frame loop;
# hider/output: sampling, filtering, displays; cli: the tessera command; util: host threads.
tessera_subdirs(util vk hider output state geom render cli)
