# libclang as bindgen finds it (through clang-sys): a shared library named libclang.so,
# libclang-*.so, or either with a version suffix, in LIBCLANG_PATH or the system's library
# folders. libclang-cpp (the C++ interface that Debian's llvm ships on its own) is not it:
# clang-sys skips it, and so does this. Sourced by scripts/setup.sh; tested by
# tests/python/test_setup.py.

# The folders clang-sys searches on Linux, one a line.
libclang_dirs() {
    [ -z "${LIBCLANG_PATH:-}" ] || echo "$LIBCLANG_PATH"
    printf '%s\n' /usr/lib /usr/lib64 /usr/local/lib /usr/lib/x86_64-linux-gnu /usr/lib/aarch64-linux-gnu
    ls -d /usr/lib/llvm-*/lib /usr/local/llvm*/lib 2>/dev/null || true
}

# The libclang libraries in the folders given, one path a line.
find_libclang() {
    local dir file
    for dir in "$@"; do
        for file in "$dir"/libclang.so "$dir"/libclang.so.* "$dir"/libclang-*.so "$dir"/libclang-*.so.*; do
            [ -e "$file" ] || continue
            case "$(basename "$file")" in libclang-cpp*) ;; *) echo "$file" ;; esac
        done
    done
}

# Clang's own headers (stddef.h), which the FMI headers include and libclang does not carry.
has_clang_headers() {
    local file
    for file in /usr/lib/llvm-*/lib/clang/*/include/stddef.h /usr/lib/clang/*/include/stddef.h \
        /usr/local/lib/clang/*/include/stddef.h; do
        [ ! -e "$file" ] || return 0
    done
    return 1
}

# Exit status 0 if bindgen can run here.
has_libclang() {
    local dirs
    mapfile -t dirs < <(libclang_dirs)
    [ -n "$(find_libclang "${dirs[@]}")" ] && has_clang_headers
}
