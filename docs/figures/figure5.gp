set terminal svg size 900,560 dynamic noenhanced font 'sans,12'
set output 'figure5.svg'
set linetype 1 lc rgb '#0072B2' dashtype 1
set linetype 2 lc rgb '#D55E00' dashtype 1
set title 'Figure 5: NG-GD with the force limit and without'
set xlabel 'training episodes'
set ylabel 'mean test cost'
set key outside below maxcols 1
set grid
set style fill transparent solid 0.2 noborder
plot 'figure5.dat' index 0 using 1:3:4 with filledcurves lt 1 notitle, 'figure5.dat' index 0 using 1:2 with lines lw 2 lt 1 title 'Table III: NG-GD (eNAC), alpha = 0.01', \
     'figure5.dat' index 1 using 1:3:4 with filledcurves lt 2 notitle, 'figure5.dat' index 1 using 1:2 with lines lw 2 lt 2 title 'Figure 5: NG-GD (alpha = 0.01) with the unbounded control signal'
