// node peer.js IN.bin OUT.bin [IN.bin OUT.bin]...: MikkTSpace on an unindexed triangle mesh, by
// the npm package `mikktspace` (the reference implementation's Rust port in WebAssembly).
// IN: a little-endian uint32 corner count N, then N positions (3 float32 each), N normals (3)
// and N texture coordinates (2), three corners a triangle. OUT: N tangents (4 float32: xyz, w),
// as the package returns them. Written by framework/mikktspace_test.cpp and
// bench/tangents_bench.cpp; installed by ./bumplab's set-up (npm ci here). Test-side only.
//
// node peer.js --time REPEATS IN.bin: runs generateTangents REPEATS times on IN and prints
// {"corners": N, "best_s": fastest call in seconds} (the benchmark's row).
'use strict';
const fs = require('fs');
const { generateTangents } = require('mikktspace');

function read(file) {
    const buf = fs.readFileSync(file);
    const n = buf.readUInt32LE(0);
    if (buf.length !== 4 + n * 32) throw new Error(`${file}: ${buf.length} bytes for ${n} corners`);
    const floats = new Float32Array(buf.buffer.slice(buf.byteOffset + 4, buf.byteOffset + buf.length));
    return {
        n,
        positions: floats.slice(0, 3 * n),
        normals: floats.slice(3 * n, 6 * n),
        uvs: floats.slice(6 * n, 8 * n),
    };
}

function main(args) {
    if (args[0] === '--time') {
        const repeats = parseInt(args[1], 10);
        const m = read(args[2]);
        let best = Infinity;
        for (let r = 0; r < repeats; ++r) {
            const t0 = process.hrtime.bigint();
            generateTangents(m.positions, m.normals, m.uvs);
            best = Math.min(best, Number(process.hrtime.bigint() - t0) / 1e9);
        }
        console.log(JSON.stringify({ corners: m.n, best_s: best }));
        return 0;
    }
    if (args.length === 0 || args.length % 2 !== 0) {
        console.error('usage: node peer.js IN.bin OUT.bin [IN.bin OUT.bin]... | --time REPEATS IN.bin');
        return 2;
    }
    for (let i = 0; i < args.length; i += 2) {
        const m = read(args[i]);
        const t = generateTangents(m.positions, m.normals, m.uvs);
        if (t.length !== 4 * m.n) throw new Error(`${args[i]}: ${t.length} floats back for ${m.n} corners`);
        fs.writeFileSync(args[i + 1], Buffer.from(t.buffer, t.byteOffset, t.byteLength));
    }
    return 0;
}

try {
    process.exit(main(process.argv.slice(2)));
} catch (e) {
    console.error(`peer.js: ${e.message}`);
    process.exit(2);
}
