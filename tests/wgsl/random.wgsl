struct SaltInfo {
    n: u32,
    row: u32,
    budget: u32,
    missing: u32,
}

@group(0) @binding(0) 
var<uniform> info: SaltInfo;
@group(0) @binding(1) 
var<storage> inputs: array<f32>;
@group(0) @binding(2) 
var<storage> uniforms: array<f32>;
@group(0) @binding(3) 
var<storage, read_write> outputs: array<f32>;
@group(0) @binding(4) 
var<storage> point_ids: array<u32>;
@group(0) @binding(5) 
var<storage, read_write> status: array<u32>;

@compute @workgroup_size(64, 1, 1) 
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    var point: u32;
    var v_Ci: vec3<f32>;

    let _e5 = info.row;
    point = (gid.x + (gid.y * _e5));
    let _e11 = info.n;
    let _e13 = point;
    if (_e13 >= _e11) {
        return;
    }
    v_Ci = vec3(0f);
    let _e20 = point;
    let _e22 = point_ids[_e20];
    let _e32 = ((0u * 1664525u) + 1013904223u);
    let _e36 = ((1663821227u * 1664525u) + 1013904223u);
    let _e38 = (((_e22 * 1664525u) + 1013904223u) + (_e32 * _e36));
    let _e40 = (_e32 + (_e36 * _e38));
    let _e42 = (_e36 + (_e38 * _e40));
    let _e59 = (((_e40 ^ (_e40 >> 16u)) * 1664525u) + 1013904223u);
    let _e63 = (((_e42 ^ (_e42 >> 16u)) * 1664525u) + 1013904223u);
    let _e65 = ((((_e38 ^ (_e38 >> 16u)) * 1664525u) + 1013904223u) + (_e59 * _e63));
    let _e67 = (_e59 + (_e63 * _e65));
    let _e69 = (_e63 + (_e65 * _e67));
    let _e93 = ((1u * 1664525u) + 1013904223u);
    let _e97 = ((1663821228u * 1664525u) + 1013904223u);
    let _e99 = (((_e22 * 1664525u) + 1013904223u) + (_e93 * _e97));
    let _e101 = (_e93 + (_e97 * _e99));
    let _e103 = (_e97 + (_e99 * _e101));
    let _e120 = (((_e101 ^ (_e101 >> 16u)) * 1664525u) + 1013904223u);
    let _e124 = (((_e103 ^ (_e103 >> 16u)) * 1664525u) + 1013904223u);
    let _e126 = ((((_e99 ^ (_e99 >> 16u)) * 1664525u) + 1013904223u) + (_e120 * _e124));
    let _e128 = (_e120 + (_e124 * _e126));
    let _e130 = (_e124 + (_e126 * _e128));
    let _e154 = ((2u * 1664525u) + 1013904223u);
    let _e158 = ((1663821229u * 1664525u) + 1013904223u);
    let _e160 = (((_e22 * 1664525u) + 1013904223u) + (_e154 * _e158));
    let _e162 = (_e154 + (_e158 * _e160));
    let _e164 = (_e158 + (_e160 * _e162));
    let _e181 = (((_e162 ^ (_e162 >> 16u)) * 1664525u) + 1013904223u);
    let _e185 = (((_e164 ^ (_e164 >> 16u)) * 1664525u) + 1013904223u);
    let _e187 = ((((_e160 ^ (_e160 >> 16u)) * 1664525u) + 1013904223u) + (_e181 * _e185));
    let _e189 = (_e181 + (_e185 * _e187));
    let _e191 = (_e185 + (_e187 * _e189));
    v_Ci = vec3<f32>((f32(((_e65 ^ (_e65 >> 16u)) >> 8u)) / 16777216f), (f32(((_e126 ^ (_e126 >> 16u)) >> 8u)) / 16777216f), (f32(((_e187 ^ (_e187 >> 16u)) >> 8u)) / 16777216f));
    let _e209 = v_Ci;
    let _e213 = info.n;
    let _e217 = point;
    outputs[((0u * _e213) + _e217)] = _e209.x;
    let _e224 = info.n;
    let _e228 = point;
    outputs[((1u * _e224) + _e228)] = _e209.y;
    let _e235 = info.n;
    let _e239 = point;
    outputs[((2u * _e235) + _e239)] = _e209.z;
}
