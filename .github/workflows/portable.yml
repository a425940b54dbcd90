# The student's part on the systems students use, for whoever hosts the project on GitHub.
# NOT RUN HERE: this project's machines have no Windows or macOS and reach no hosted runner.
# What was run instead, on Debian: tools/windows-check (MinGW-w64 and Wine) and
# tools/macos-profile-check (clang, libc++, OpenGL 4.1 forward-compatible); docs/platforms.md,
# "The Windows and macOS checks", says what each proves and what it cannot.
#
# Each job builds the student's part of the tree with the system's packages and runs the
# tests that need no GPU window; the MSYS2 job builds the grader too (MinGW-w64's, without the
# Linux sandbox) and grades solutions/ with the shipped reference data, as tools/windows-check
# does under Wine. Hosted runners have no GPU: the GL tests need a software OpenGL (Mesa's
# llvmpipe), which Ubuntu has and MSYS2 packages (its opengl32.dll, put beside the programs,
# which Windows' loader takes before its own); on macOS the GL tests are left out (-LE gl)
# until a runner with a driver is found, and there is no self-check there yet
# (docs/platforms.md, "What a self-check on macOS and with Visual Studio still needs").
name: portable
on:
  workflow_dispatch:
  push:
    paths: ["framework/**", "scenes/**", "labs/**", "cmake/**", "CMakeLists.txt", "CMakePresets.json", "vcpkg.json"]

jobs:
  ubuntu:
    runs-on: ubuntu-24.04
    steps:
      - uses: actions/checkout@v4
      - name: the README's two commands
        run: |
          sudo ./bumplab build
          sudo xvfb-run -a ./bumplab test -L gl

  windows-msys2:
    runs-on: windows-2022
    defaults:
      run:
        shell: msys2 {0}
    steps:
      - uses: actions/checkout@v4
      - uses: msys2/setup-msys2@v2
        with:
          msystem: UCRT64
          install: >-
            mingw-w64-ucrt-x86_64-gcc mingw-w64-ucrt-x86_64-cmake mingw-w64-ucrt-x86_64-ninja
            mingw-w64-ucrt-x86_64-glfw mingw-w64-ucrt-x86_64-glm mingw-w64-ucrt-x86_64-doctest
            mingw-w64-ucrt-x86_64-nlohmann-json mingw-w64-ucrt-x86_64-zlib mingw-w64-ucrt-x86_64-stb
            mingw-w64-ucrt-x86_64-tinyobjloader mingw-w64-ucrt-x86_64-python-pip
            mingw-w64-ucrt-x86_64-mesa
      - name: glad 2 (the GL loader's generator) and tinygltf's header
        run: |
          pip install glad2
          # tinygltf is a single header; where MSYS2 has no package of it the workflow fails here.
          pacman -S --noconfirm mingw-w64-ucrt-x86_64-tinygltf
      - run: cmake --preset msys2-ucrt64
      - run: cmake --build --preset msys2-ucrt64
      - name: Mesa's software OpenGL beside the programs (a runner has no GPU driver)
        run: cp /ucrt64/bin/opengl32.dll /ucrt64/bin/libgallium_wgl.dll build-ucrt64/bin/
      - run: ctest --preset msys2-ucrt64
      - name: the self-check's grader on the solutions (full marks, as under Wine)
        run: |
          build-ucrt64/bin/bumplab_grader --config build-ucrt64/grader/config.json grade solutions \
            --public --reference-data grader/reference --no-sandbox --out out/solutions
          python -c "import json; r = json.load(open('out/solutions/results.json')); m = sum(t['max_score'] for t in r['tests']); print(r['score'], '/', m); assert r['score'] == m"

  windows-vcpkg:
    runs-on: windows-2022
    steps:
      - uses: actions/checkout@v4
      - name: glad 2
        run: pip install glad2
      - name: "configure (vcpkg.json names the libraries)"
        run: cmake --preset vs2022-vcpkg
        env:
          VCPKG_ROOT: ${{ env.VCPKG_INSTALLATION_ROOT }}
      - run: cmake --build --preset vs2022-vcpkg
      - run: ctest --preset vs2022-vcpkg -LE gl

  macos-homebrew:
    runs-on: macos-14
    steps:
      - uses: actions/checkout@v4
      - name: Homebrew's packages, glad 2
        run: |
          brew install cmake ninja glfw glm doctest nlohmann-json
          python3 -m pip install --break-system-packages glad2
      - run: cmake --preset macos-homebrew
      - run: cmake --build --preset macos-homebrew
      - run: ctest --preset macos-homebrew -LE gl
