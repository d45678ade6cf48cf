/* QEMU's mps2-an500 (cortex-m-rt's link.x includes this). */
MEMORY
{
    FLASH : ORIGIN = 0x00000000, LENGTH = 4M
    RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
