struct SaltInfo {
    n: u32,
    row: u32,
    budget: u32,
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
    var v_Kd: f32;
    var v_Ci: vec3<f32>;
    var v_s: f32;
    var v_t: f32;

    let _e5 = info.row;
    point = (gid.x + (gid.y * _e5));
    let _e11 = info.n;
    let _e13 = point;
    if (_e13 >= _e11) {
        return;
    }
    v_Ci = vec3(0f);
    let _e20 = info.n;
    let _e24 = point;
    let _e28 = inputs[((0u * _e20) + _e24)];
    v_s = _e28;
    let _e32 = info.n;
    let _e36 = point;
    let _e40 = inputs[((1u * _e32) + _e36)];
    v_t = _e40;
    v_Kd = 0.5f;
    let _e45 = v_s;
    let _e47 = v_Kd;
    let _e50 = v_t;
    let _e54 = v_s;
    v_Ci = vec3<f32>((_e45 * _e47), (_e50 + 1f), (_e54 - (0.25f * floor((_e54 / 0.25f)))));
    let _e63 = v_Ci;
    let _e67 = info.n;
    let _e71 = point;
    outputs[((0u * _e67) + _e71)] = _e63.x;
    let _e78 = info.n;
    let _e82 = point;
    outputs[((1u * _e78) + _e82)] = _e63.y;
    let _e89 = info.n;
    let _e93 = point;
    outputs[((2u * _e89) + _e93)] = _e63.z;
}
