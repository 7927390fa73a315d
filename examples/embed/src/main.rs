//! `cargo run -p salt-embed-example`: embeds Salt every way and prints
//! what each path computed.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let r = salt_embed_example::run()?;
    println!("Salt interpreter, Ci of point 0: {:?}", r.interp[0]);
    match (&r.salt_gpu, &r.own_device, &r.adapter) {
        (Some(g), Some(o), Some(a)) => {
            println!("Salt GPU runtime ({a}): {:?}", g[0]);
            println!("application's own wgpu device:  {:?}", o[0]);
        }
        _ => println!("no GPU adapter: the GPU paths did not run"),
    }
    for (name, plane, own) in &r.planes {
        if let Some(image) = own {
            let worst = image
                .iter()
                .zip(plane)
                .map(|(a, b)| a.abs_diff(*b))
                .max()
                .unwrap_or(0);
            println!(
                "{name} in the application's own render pipeline: within {worst}/255 of Salt's render"
            );
        }
    }
    std::fs::write("embed.rgba", &r.image)?;
    println!("wrote embed.rgba (64x64 RGBA8 of the default sphere)");
    Ok(())
}
