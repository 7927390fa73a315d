// Ken Perlin's improved noise (2002) in 3D, written by hand in WGSL the
// way one would without Salt: the benchmark's yardstick for Salt's
// generated `perlin02` kernel (`cargo bench -p salt-runtime --bench gpu`).
// Same bindings as Salt's kernels (see README): info, inputs (x, y, z as
// structure of arrays), outputs.

struct Info {
    n: u32,
    row: u32,
    budget: u32,
    missing: u32,
}

@group(0) @binding(0) var<uniform> info: Info;
@group(0) @binding(1) var<storage, read> inputs: array<f32>;
@group(0) @binding(3) var<storage, read_write> outputs: array<f32>;

var<private> perm: array<i32, 256> = array<i32, 256>(
    151, 160, 137, 91, 90, 15, 131, 13, 201, 95, 96, 53, 194, 233, 7, 225,
    140, 36, 103, 30, 69, 142, 8, 99, 37, 240, 21, 10, 23, 190, 6, 148,
    247, 120, 234, 75, 0, 26, 197, 62, 94, 252, 219, 203, 117, 35, 11, 32,
    57, 177, 33, 88, 237, 149, 56, 87, 174, 20, 125, 136, 171, 168, 68, 175,
    74, 165, 71, 134, 139, 48, 27, 166, 77, 146, 158, 231, 83, 111, 229, 122,
    60, 211, 133, 230, 220, 105, 92, 41, 55, 46, 245, 40, 244, 102, 143, 54,
    65, 25, 63, 161, 1, 216, 80, 73, 209, 76, 132, 187, 208, 89, 18, 169,
    200, 196, 135, 130, 116, 188, 159, 86, 164, 100, 109, 198, 173, 186, 3, 64,
    52, 217, 226, 250, 124, 123, 5, 202, 38, 147, 118, 126, 255, 82, 85, 212,
    207, 206, 59, 227, 47, 16, 58, 17, 182, 189, 28, 42, 223, 183, 170, 213,
    119, 248, 152, 2, 44, 154, 163, 70, 221, 153, 101, 155, 167, 43, 172, 9,
    129, 22, 39, 253, 19, 98, 108, 110, 79, 113, 224, 232, 178, 185, 112, 104,
    218, 246, 97, 228, 251, 34, 242, 193, 238, 210, 144, 12, 191, 179, 162, 241,
    81, 51, 145, 235, 249, 14, 239, 107, 49, 192, 214, 31, 181, 199, 106, 157,
    184, 84, 204, 176, 115, 121, 50, 45, 127, 4, 150, 254, 138, 236, 205, 93,
    222, 114, 67, 29, 24, 72, 243, 141, 128, 195, 78, 66, 215, 61, 156, 180,
);

fn p(i: i32) -> i32 {
    return perm[i & 255];
}

fn fade(t: f32) -> f32 {
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

fn grad(hash: i32, x: f32, y: f32, z: f32) -> f32 {
    let h = hash & 15;
    let u = select(y, x, h < 8);
    let v = select(select(z, x, h == 12 || h == 14), y, h < 4);
    return select(-u, u, (h & 1) == 0) + select(-v, v, (h & 2) == 0);
}

fn noise3(q: vec3<f32>) -> f32 {
    let fl = floor(q);
    let xi = i32(fl.x) & 255;
    let yi = i32(fl.y) & 255;
    let zi = i32(fl.z) & 255;
    let f = q - fl;
    let x = f.x;
    let y = f.y;
    let z = f.z;
    let u = fade(x);
    let v = fade(y);
    let w = fade(z);
    let a = p(xi) + yi;
    let aa = p(a) + zi;
    let ab = p(a + 1) + zi;
    let b = p(xi + 1) + yi;
    let ba = p(b) + zi;
    let bb = p(b + 1) + zi;
    return mix(
        mix(mix(grad(p(aa), x, y, z), grad(p(ba), x - 1.0, y, z), u),
            mix(grad(p(ab), x, y - 1.0, z), grad(p(bb), x - 1.0, y - 1.0, z), u), v),
        mix(mix(grad(p(aa + 1), x, y, z - 1.0), grad(p(ba + 1), x - 1.0, y, z - 1.0), u),
            mix(grad(p(ab + 1), x, y - 1.0, z - 1.0), grad(p(bb + 1), x - 1.0, y - 1.0, z - 1.0), u), v),
        w);
}

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x + gid.y * info.row;
    let n = info.n;
    if (i >= n) {
        return;
    }
    outputs[i] = noise3(vec3<f32>(inputs[i], inputs[n + i], inputs[2u * n + i]));
}
