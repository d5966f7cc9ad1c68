set terminal svg size 970,640 dynamic noenhanced font 'sans,12'
set output 'table4.svg'
set linetype 1 lc rgb '#0072B2' dashtype 1
set linetype 2 lc rgb '#D55E00' dashtype 1
set linetype 3 lc rgb '#009E73' dashtype 1
set linetype 4 lc rgb '#CC79A7' dashtype 1
set linetype 5 lc rgb '#E69F00' dashtype 1
set linetype 6 lc rgb '#56B4E9' dashtype 1
set title 'The noisy plant (Table IV)'
set xlabel 'training episodes'
set ylabel 'mean test cost'
set key outside below maxcols 1
set grid
set logscale x
set xrange [20:*]
set xtics add ('0' 25)
set style fill transparent solid 0.2 noborder
plot 'table4.dat' index 0 using ($1 > 0 ? $1 : 25):3:4 with filledcurves lt 1 notitle, 'table4.dat' index 0 using ($1 > 0 ? $1 : 25):2 with lines lw 2 lt 1 title 'Table IV: FD-GD on the noisy plant (noise level 0.05), alpha = 0.001', \
     'table4.dat' index 1 using ($1 > 0 ? $1 : 25):3:4 with filledcurves lt 2 notitle, 'table4.dat' index 1 using ($1 > 0 ? $1 : 25):2 with lines lw 2 lt 2 title 'Table IV: FD-Rprop on the noisy plant (noise level 0.05)', \
     'table4.dat' index 2 using ($1 > 0 ? $1 : 25):3:4 with filledcurves lt 3 notitle, 'table4.dat' index 2 using ($1 > 0 ? $1 : 25):2 with lines lw 2 lt 3 title 'Table IV, matched: VPG-GD on the noisy plant, alpha = 0.2 with step_mean scaling', \
     'table4.dat' index 3 using ($1 > 0 ? $1 : 25):3:4 with filledcurves lt 4 notitle, 'table4.dat' index 3 using ($1 > 0 ? $1 : 25):2 with lines lw 2 lt 4 title 'Table IV: VPG-Rprop on the noisy plant (noise level 0.05)', \
     'table4.dat' index 4 using ($1 > 0 ? $1 : 25):3:4 with filledcurves lt 5 notitle, 'table4.dat' index 4 using ($1 > 0 ? $1 : 25):2 with lines lw 2 lt 5 title 'Table IV: ENAC-GD on the noisy plant (noise level 0.05), alpha = 0.01', \
     'table4.dat' index 5 using ($1 > 0 ? $1 : 25):3:4 with filledcurves lt 6 notitle, 'table4.dat' index 5 using ($1 > 0 ? $1 : 25):2 with lines lw 2 lt 6 title 'Table IV: ENAC-Rprop on the noisy plant (noise level 0.05)'
