# SPDX-License-Identifier: MIT
# render/: the offscreen renderer (OSMesa + FreeType + libpng) as the static library
# regolith_render; other folders use render_dep.
render_inc = include_directories('include')
render_lib = static_library('regolith_render',
  files('colormap.c', 'context.c', 'impostor.c', 'overlay.c', 'png.c', 'status.c', 'text.c'),
  include_directories : render_inc,
  dependencies : [error_dep, m_dep, png_dep, osmesa_dep, freetype_dep])
render_dep = declare_dependency(link_with : render_lib,
  include_directories : render_inc,
  dependencies : [error_dep, m_dep, png_dep, osmesa_dep, freetype_dep])
