# Colour below every layer that stores or shades it: the RGB Spectrum (header only) and the
# sRGB transfer functions that textures, the PNG preview and the error map share.
target_sources(tripla_core PRIVATE srgb.cpp)
