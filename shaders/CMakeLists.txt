voltex_add_shaders(TARGET voltex_shaders SOURCES
  gbuffer.vert gbuffer.frag shadow_map.vert shadow_map_alpha.vert shadow_map_alpha.frag
  deferred_lighting.comp tonemap.comp skinning.comp exposure.comp fxaa.comp
  rt_shadow.comp rt_shadow.rgen rt_shadow.rmiss rt_alpha.rahit
  rt_soft_shadow.comp rt_soft_shadow.rgen rt_soft_shadow.rmiss rt_soft_shadow.rchit
  transparent.comp transparent.rgen transparent.rmiss transparent.rchit
  shadow_temporal.comp shadow_spatial_along.comp shadow_spatial_across.comp shadow_edge_fit.comp
  shadow_edge_fit_lanes8.comp
  history_copy.comp
  ibl_environment.comp ibl_downsample.comp ibl_irradiance.comp ibl_prefilter.comp ibl_brdf_lut.comp
  ssgi_prepare.comp ssgi_trace.comp ssgi_denoise.comp ssgi_upsample.comp
  rt_bare_gen.comp rt_bare.comp rt_bare.rgen)  # voltex_bench's bare shadow-ray kernel
