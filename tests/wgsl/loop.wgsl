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
    var v_i: f32;
    var v_sum: f32;
    var v_Ci: vec3<f32>;
    var salt_iterations1_: u32;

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
    salt_iterations1_ = 0u;
    loop {
        let _e27 = salt_iterations1_;
        let _e29 = (_e27 + 1u);
        salt_iterations1_ = _e29;
        let _e32 = info.budget;
        if (_e29 > _e32) {
            let _e36 = point;
            status[_e36] = 1u;
            break;
        }
        let _e40 = v_i;
        if !((_e40 < 4f)) {
            break;
        }
        let _e45 = v_i;
        if (_e45 == 2f) {
            continue;
        }
        let _e49 = v_sum;
        let _e51 = v_i;
        v_sum = (_e49 + _e51);
        continuing {
            let _e55 = v_i;
            v_i = (_e55 + 1f);
        }
    }
    let _e60 = v_sum;
    v_Ci = vec3(_e60);
    let _e64 = v_Ci;
    let _e68 = info.n;
    let _e72 = point;
    outputs[((0u * _e68) + _e72)] = _e64.x;
    let _e79 = info.n;
    let _e83 = point;
    outputs[((1u * _e79) + _e83)] = _e64.y;
    let _e90 = info.n;
    let _e94 = point;
    outputs[((2u * _e90) + _e94)] = _e64.z;
}
