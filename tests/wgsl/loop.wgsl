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
    v_i = 0f;
    loop {
        let _e25 = salt_iterations;
        let _e27 = (_e25 + 1u);
        salt_iterations = _e27;
        let _e30 = info.budget;
        if (_e27 > _e30) {
            let _e34 = point;
            status[_e34] = 1u;
            break;
        }
        let _e38 = v_i;
        if !((_e38 < 4f)) {
            break;
        }
        let _e43 = v_i;
        if (_e43 == 2f) {
            continue;
        }
        let _e47 = v_sum;
        let _e49 = v_i;
        v_sum = (_e47 + _e49);
        continuing {
            let _e53 = v_i;
            v_i = (_e53 + 1f);
        }
    }
    let _e58 = v_sum;
    v_Ci = vec3(_e58);
    let _e62 = v_Ci;
    let _e66 = info.n;
    let _e70 = point;
    outputs[((0u * _e66) + _e70)] = _e62.x;
    let _e77 = info.n;
    let _e81 = point;
    outputs[((1u * _e77) + _e81)] = _e62.y;
    let _e88 = info.n;
    let _e92 = point;
    outputs[((2u * _e88) + _e92)] = _e62.z;
}
