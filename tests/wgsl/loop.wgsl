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
@group(0) @binding(5) 
var<storage, read_write> status: array<u32>;

@compute @workgroup_size(64, 1, 1) 
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    var point: u32;
    var v_i: f32;
    var v_sum: f32;
    var v_Ci: vec3<f32>;
    var salt_iterations: u32;

    let _e5 = info.row;
    point = (gid.x + (gid.y * _e5));
    let _e11 = info.n;
    let _e13 = point;
    if (_e13 >= _e11) {
        return;
    }
    v_Ci = vec3(0f);
    v_i = 0f;
    v_sum = 0f;
    loop {
        let _e24 = salt_iterations;
        let _e26 = (_e24 + 1u);
        salt_iterations = _e26;
        let _e29 = info.budget;
        if (_e26 > _e29) {
            let _e33 = point;
            status[_e33] = 1u;
            break;
        }
        let _e37 = v_i;
        if !((_e37 < 4f)) {
            break;
        }
        if (_e37 == 2f) {
            continue;
        }
        let _e42 = v_sum;
        v_sum = (_e42 + _e37);
        continuing {
            let _e46 = v_i;
            v_i = (_e46 + 1f);
        }
    }
    let _e50 = v_sum;
    v_Ci = vec3(_e50);
    let _e54 = v_Ci;
    let _e58 = info.n;
    let _e62 = point;
    outputs[((0u * _e58) + _e62)] = _e54.x;
    let _e69 = info.n;
    let _e73 = point;
    outputs[((1u * _e69) + _e73)] = _e54.y;
    let _e80 = info.n;
    let _e84 = point;
    outputs[((2u * _e80) + _e84)] = _e54.z;
}
