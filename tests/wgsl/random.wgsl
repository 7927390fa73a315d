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
    let _e30 = ((bitcast<i32>(_e22) * 1664525i) + 1013904223i);
    let _e32 = ((0i * 1664525i) + 1013904223i);
    let _e34 = ((1663821227i * 1664525i) + 1013904223i);
    let _e36 = (_e30 + (_e32 * _e34));
    let _e38 = (_e32 + (_e34 * _e36));
    let _e40 = (_e34 + (_e36 * _e38));
    let _e65 = (((_e38 ^ bitcast<i32>((bitcast<u32>(_e38) >> (bitcast<u32>(16i) & 31u)))) * 1664525i) + 1013904223i);
    let _e67 = (((_e40 ^ bitcast<i32>((bitcast<u32>(_e40) >> (bitcast<u32>(16i) & 31u)))) * 1664525i) + 1013904223i);
    let _e69 = ((((_e36 ^ bitcast<i32>((bitcast<u32>(_e36) >> (bitcast<u32>(16i) & 31u)))) * 1664525i) + 1013904223i) + (_e65 * _e67));
    let _e71 = (_e65 + (_e67 * _e69));
    let _e73 = (_e67 + (_e69 * _e71));
    let t87_ = (_e71 ^ bitcast<i32>((bitcast<u32>(_e71) >> (bitcast<u32>(16i) & 31u))));
    let t92_ = (bitcast<u32>(_e73) >> (bitcast<u32>(16i) & 31u));
    let t100_ = (bitcast<u32>((_e69 ^ bitcast<i32>((bitcast<u32>(_e69) >> (bitcast<u32>(16i) & 31u))))) >> (bitcast<u32>(8i) & 31u));
    let _e108 = ((1i * 1664525i) + 1013904223i);
    let _e110 = ((1663821228i * 1664525i) + 1013904223i);
    let _e112 = (_e30 + (_e108 * _e110));
    let _e114 = (_e108 + (_e110 * _e112));
    let _e116 = (_e110 + (_e112 * _e114));
    let _e141 = (((_e114 ^ bitcast<i32>((bitcast<u32>(_e114) >> (bitcast<u32>(16i) & 31u)))) * 1664525i) + 1013904223i);
    let _e143 = (((_e116 ^ bitcast<i32>((bitcast<u32>(_e116) >> (bitcast<u32>(16i) & 31u)))) * 1664525i) + 1013904223i);
    let _e145 = ((((_e112 ^ bitcast<i32>((bitcast<u32>(_e112) >> (bitcast<u32>(16i) & 31u)))) * 1664525i) + 1013904223i) + (_e141 * _e143));
    let _e147 = (_e141 + (_e143 * _e145));
    let _e149 = (_e143 + (_e145 * _e147));
    let t163_ = (_e147 ^ bitcast<i32>((bitcast<u32>(_e147) >> (bitcast<u32>(16i) & 31u))));
    let t168_ = (bitcast<u32>(_e149) >> (bitcast<u32>(16i) & 31u));
    let t175_ = (bitcast<u32>((_e145 ^ bitcast<i32>((bitcast<u32>(_e145) >> (bitcast<u32>(16i) & 31u))))) >> (bitcast<u32>(8i) & 31u));
    let _e182 = ((2i * 1664525i) + 1013904223i);
    let _e184 = ((1663821229i * 1664525i) + 1013904223i);
    let _e186 = (_e30 + (_e182 * _e184));
    let _e188 = (_e182 + (_e184 * _e186));
    let _e190 = (_e184 + (_e186 * _e188));
    let _e215 = (((_e188 ^ bitcast<i32>((bitcast<u32>(_e188) >> (bitcast<u32>(16i) & 31u)))) * 1664525i) + 1013904223i);
    let _e217 = (((_e190 ^ bitcast<i32>((bitcast<u32>(_e190) >> (bitcast<u32>(16i) & 31u)))) * 1664525i) + 1013904223i);
    let _e219 = ((((_e186 ^ bitcast<i32>((bitcast<u32>(_e186) >> (bitcast<u32>(16i) & 31u)))) * 1664525i) + 1013904223i) + (_e215 * _e217));
    let _e221 = (_e215 + (_e217 * _e219));
    let _e223 = (_e217 + (_e219 * _e221));
    let t237_ = (_e221 ^ bitcast<i32>((bitcast<u32>(_e221) >> (bitcast<u32>(16i) & 31u))));
    let t242_ = (bitcast<u32>(_e223) >> (bitcast<u32>(16i) & 31u));
    let t249_ = (bitcast<u32>((_e219 ^ bitcast<i32>((bitcast<u32>(_e219) >> (bitcast<u32>(16i) & 31u))))) >> (bitcast<u32>(8i) & 31u));
    v_Ci = vec3<f32>((f32(bitcast<i32>(t100_)) / 16777216f), (f32(bitcast<i32>(t175_)) / 16777216f), (f32(bitcast<i32>(t249_)) / 16777216f));
    let _e256 = v_Ci;
    let _e260 = info.n;
    let _e264 = point;
    outputs[((0u * _e260) + _e264)] = _e256.x;
    let _e271 = info.n;
    let _e275 = point;
    outputs[((1u * _e271) + _e275)] = _e256.y;
    let _e282 = info.n;
    let _e286 = point;
    outputs[((2u * _e282) + _e286)] = _e256.z;
}
