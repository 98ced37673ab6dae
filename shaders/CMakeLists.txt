voltex_add_shaders(TARGET voltex_shaders SOURCES
  gbuffer.vert gbuffer.frag shadow_map.vert fullscreen.vert
  deferred_lighting.frag tonemap.frag
  rt_shadow.comp rt_shadow.rgen rt_shadow.rmiss)
