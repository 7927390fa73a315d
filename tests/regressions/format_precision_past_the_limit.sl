// Once a panic in `format` (Rust's formatter refuses precisions past
// 65,535), which also held a playground slot for good; now an error.
surface fmt()
{
    string q = format("%.2147483647f and %.65536f", 1, 2);
    printf("%.999999999f\n", 1.5);
    Ci = 1;
}
