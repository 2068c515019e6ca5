# render/'s unit tests: walkers drawn to PNG and GIF.
strider_add_test(render_test LIBS strider_render)
