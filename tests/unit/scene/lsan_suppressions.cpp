// LeakSanitizer suppressions compiled into the scene tests (and the fuzz driver), the
// documented way to ship them with a binary. OpenImageIO 2.4's ImageInput::open, when
// decoding fails, copies the reader's error string into storage that is never freed (the
// report points at OpenImageIO_v2_4::ImageInput::geterror, called inside open). It is one
// string per failed open, owned by the library, not by tripla —
// tests/unit/scene/texture_test.cpp, Texture.UndecodableBytesThrowNamingTheImage.
extern "C" const char* __lsan_default_suppressions() {
    return "leak:OpenImageIO_v2_4::ImageInput::geterror\n";
}
