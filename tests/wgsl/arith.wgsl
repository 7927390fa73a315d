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
    let _e17 = info.n;
    let _e21 = point;
    let _e25 = inputs[((0u * _e17) + _e21)];
    let _e28 = info.n;
    let _e32 = point;
    let _e36 = inputs[((1u * _e28) + _e32)];
    v_Ci = vec3<f32>((_e25 * 0.5f), (_e36 + 1f), (_e25 - (0.25f * floor((_e25 / 0.25f)))));
    let _e49 = v_Ci;
    let _e53 = info.n;
    let _e57 = point;
    outputs[((0u * _e53) + _e57)] = _e49.x;
    let _e64 = info.n;
    let _e68 = point;
    outputs[((1u * _e64) + _e68)] = _e49.y;
    let _e75 = info.n;
    let _e79 = point;
    outputs[((2u * _e75) + _e79)] = _e49.z;
}
